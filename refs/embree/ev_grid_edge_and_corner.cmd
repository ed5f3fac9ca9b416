# Embree 3 tutorial command lines for this scene (written by limn export).
# Run from this folder. Outputs are 8-bit linear, clamped, truncated.
viewer -i ev_grid_edge_and_corner.xml --vp 1.6 -4.2 4.6 --vi 0 0 0 --vu 0 0 1.0 --fov 36.0 --size 96 96 --shader eyelight -o ev_grid_edge_and_corner.eyelight.ppm
viewer -i ev_grid_edge_and_corner.xml --vp 1.6 -4.2 4.6 --vi 0 0 0 --vu 0 0 1.0 --fov 36.0 --size 96 96 --shader Ng -o ev_grid_edge_and_corner.Ng.ppm
pathtracer -i ev_grid_edge_and_corner.xml --vp 1.6 -4.2 4.6 --vi 0 0 0 --vu 0 0 1.0 --fov 36.0 --size 96 96 --spp 1 --max-path-length 1 -o ev_grid_edge_and_corner.pathtracer.ppm
