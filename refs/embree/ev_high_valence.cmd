# Embree 3 tutorial command lines for this scene (written by limn export).
# Run from this folder. Outputs are 8-bit linear, clamped, truncated.
viewer -i ev_high_valence.xml --vp 3.0 3.4 4.0 --vi 0 0 0 --vu 0 1.0 0 --fov 36.0 --size 96 96 --shader eyelight -o ev_high_valence.eyelight.ppm
viewer -i ev_high_valence.xml --vp 3.0 3.4 4.0 --vi 0 0 0 --vu 0 1.0 0 --fov 36.0 --size 96 96 --shader Ng -o ev_high_valence.Ng.ppm
pathtracer -i ev_high_valence.xml --vp 3.0 3.4 4.0 --vi 0 0 0 --vu 0 1.0 0 --fov 36.0 --size 96 96 --spp 1 --max-path-length 1 -o ev_high_valence.pathtracer.ppm
