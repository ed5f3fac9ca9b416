# Embree 3 tutorial command lines for this scene (written by limn export).
# Run from this folder. Outputs are 8-bit linear, clamped, truncated.
viewer -i ev_mixed_polygons.xml --vp 3.0 2.4 4.4 --vi 0 0 0 --vu 0 1.0 0 --fov 36.0 --size 96 96 --shader eyelight -o ev_mixed_polygons.eyelight.ppm
viewer -i ev_mixed_polygons.xml --vp 3.0 2.4 4.4 --vi 0 0 0 --vu 0 1.0 0 --fov 36.0 --size 96 96 --shader Ng -o ev_mixed_polygons.Ng.ppm
pathtracer -i ev_mixed_polygons.xml --vp 3.0 2.4 4.4 --vi 0 0 0 --vu 0 1.0 0 --fov 36.0 --size 96 96 --spp 1 --max-path-length 1 -o ev_mixed_polygons.pathtracer.ppm
