# Embree 3 tutorial command lines for this scene (written by limn export).
# Run from this folder. Outputs are 8-bit linear, clamped, truncated.
viewer -i pt_direct_butterfly.xml --vp 3.4 3.0 4.6 --vi 0 -0.3 0 --vu 0 1.0 0 --fov 38.0 --size 96 96 --shader eyelight -o pt_direct_butterfly.eyelight.ppm
viewer -i pt_direct_butterfly.xml --vp 3.4 3.0 4.6 --vi 0 -0.3 0 --vu 0 1.0 0 --fov 38.0 --size 96 96 --shader Ng -o pt_direct_butterfly.Ng.ppm
pathtracer -i pt_direct_butterfly.xml --vp 3.4 3.0 4.6 --vi 0 -0.3 0 --vu 0 1.0 0 --fov 38.0 --size 96 96 --spp 1024 --max-path-length 1 --directionallight -0.3577709 -0.8944272 -0.26832816 2.0 2.0 2.0 --ambientlight 0.25 0.25 0.25 -o pt_direct_butterfly.pathtracer.ppm
