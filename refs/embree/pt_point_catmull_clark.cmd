# Embree 3 tutorial command lines for this scene (written by limn export).
# Run from this folder. Outputs are 8-bit linear, clamped, truncated.
viewer -i pt_point_catmull_clark.xml --vp 3.4 3.0 4.6 --vi 0 -0.3 0 --vu 0 1.0 0 --fov 38.0 --size 96 96 --shader eyelight -o pt_point_catmull_clark.eyelight.ppm
viewer -i pt_point_catmull_clark.xml --vp 3.4 3.0 4.6 --vi 0 -0.3 0 --vu 0 1.0 0 --fov 38.0 --size 96 96 --shader Ng -o pt_point_catmull_clark.Ng.ppm
pathtracer -i pt_point_catmull_clark.xml --vp 3.4 3.0 4.6 --vi 0 -0.3 0 --vu 0 1.0 0 --fov 38.0 --size 96 96 --spp 1024 --max-path-length 1 --pointlight 1.5 3.0 2.0 9.0 9.0 9.0 --ambientlight 0.25 0.25 0.25 -o pt_point_catmull_clark.pathtracer.ppm
