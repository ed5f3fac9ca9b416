#!/bin/sh
# Makes the OpenImageIO-written files that tests/image_oiio.rs reads: an independent
# writer for every format limn reads. Needs oiiotool (apt-get install -y openimageio-tools).
# Run from this directory: sh make_oiio_refs.sh
set -e
command -v oiiotool >/dev/null || apt-get install -y openimageio-tools
# 7x5 linear float source: a gradient with HDR and tiny values.
oiiotool --pattern fill:topleft=0.0,0.2,1.5:topright=1.0,0.0,0.01:bottomleft=0.25,0.75,0.5:bottomright=4.0,0.5,0.001 7x5 3 \
    -d float -o oiio_float.exr
# Half-float beauty plus an `albedo` layer and a one-channel `depth.Z`, one part.
oiiotool oiio_float.exr --pattern constant:color=0.1,0.2,0.3 7x5 3 --chnames albedo.R,albedo.G,albedo.B --chappend \
    --pattern constant:color=42.5 7x5 1 --chnames depth.Z --chappend -d half -o oiio_layers_half.exr
# Display formats: clamp, linear -> sRGB, quantise.
oiiotool oiio_float.exr --clamp:min=0:max=1 --colorconvert linear sRGB -d uint16 -o oiio_srgb16.png
oiiotool oiio_float.exr --clamp:min=0:max=1 --colorconvert linear sRGB -d uint8 -o oiio_srgb8.png
oiiotool oiio_srgb8.png -o oiio_srgb8.ppm
oiiotool oiio_srgb8.png -o oiio_srgb8.tga
oiiotool oiio_srgb8.png --compression rle -o oiio_srgb8_rle.tga
