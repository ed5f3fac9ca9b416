# Embree 3 tutorial command lines for this scene (written by limn export).
# Run from this folder. Outputs are 8-bit linear, clamped, truncated.
viewer -i ev_cube_corner.xml --vp 3.2 2.6 4.0 --vi 0 0 0 --vu 0 1.0 0 --fov 36.0 --size 96 96 --shader eyelight -o ev_cube_corner.eyelight.ppm
viewer -i ev_cube_corner.xml --vp 3.2 2.6 4.0 --vi 0 0 0 --vu 0 1.0 0 --fov 36.0 --size 96 96 --shader Ng -o ev_cube_corner.Ng.ppm
pathtracer -i ev_cube_corner.xml --vp 3.2 2.6 4.0 --vi 0 0 0 --vu 0 1.0 0 --fov 36.0 --size 96 96 --spp 1 --max-path-length 1 -o ev_cube_corner.pathtracer.ppm
