//! OpenEXR via the `exr` crate: one part, float32 channels. The beauty is `R`,`G`,`B`;
//! each AOV's channels are prefixed by its name (`albedo.R`, `depth.Z`), the naming
//! OpenEXR calls layers and that OIIO, Blender and Nuke read.

use std::collections::BTreeMap;
use std::path::Path;

use exr::prelude::*;

use super::atomic::write_atomically;
use super::{image_error, Aov, RgbImage};
use crate::Result;

/// Writes `beauty` and `aovs` as one float32 EXR (lossless ZIP compression).
pub fn write_exr(path: &Path, beauty: &RgbImage, aovs: &[Aov]) -> Result<()> {
    let (w, h) = (beauty.width as usize, beauty.height as usize);
    if beauty.pixels.len() != w * h {
        return Err(image_error(
            path,
            "beauty pixel count does not match its size",
        ));
    }
    if w == 0 || h == 0 {
        return Err(image_error(path, "cannot write an empty image"));
    }
    let mut channels: Vec<AnyChannel<FlatSamples>> = (0..3)
        .map(|c| {
            let name = ["R", "G", "B"][c];
            AnyChannel::new(
                name,
                FlatSamples::F32(beauty.pixels.iter().map(|p| p[c]).collect()),
            )
        })
        .collect();
    for aov in aovs {
        let n = aov.channels.len();
        if aov.name.is_empty() || aov.name.contains('.') {
            return Err(image_error(
                path,
                format!("AOV name `{}` must be non-empty without dots", aov.name),
            ));
        }
        if n == 0 || aov.data.len() != w * h * n {
            return Err(image_error(
                path,
                format!(
                    "AOV `{}` has {} values; expected {w}x{h}x{n} for channels {:?}",
                    aov.name,
                    aov.data.len(),
                    aov.channels
                ),
            ));
        }
        for (c, channel) in aov.channels.iter().enumerate() {
            let samples = aov.data.iter().skip(c).step_by(n).copied().collect();
            channels.push(AnyChannel::new(
                format!("{}.{}", aov.name, channel).as_str(),
                FlatSamples::F32(samples),
            ));
        }
    }
    let mut names: Vec<String> = channels.iter().map(|c| c.name.to_string()).collect();
    names.sort();
    if names.windows(2).any(|p| p[0] == p[1]) {
        return Err(image_error(
            path,
            "duplicate EXR channel names among the AOVs",
        ));
    }
    let layer = Layer::new(
        (w, h),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(SmallVec::from_vec(channels)),
    );
    let image = Image::from_layer(layer);
    write_atomically(path, |out| {
        image
            .write()
            .to_buffered(out)
            .map_err(|e| image_error(path, format!("EXR encoding failed: {e}")))
    })
}

/// Reads an EXR: the beauty (channels `R`,`G`,`B` without prefix, or a lone `Y`) and every
/// other channel group as an [`Aov`] named by its prefix. Multi-part files are flattened
/// with each part's name as a prefix.
pub fn read_exr_layers(path: &Path) -> Result<(RgbImage, Vec<Aov>)> {
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(path)
        .map_err(|e| match e {
            exr::error::Error::Io(io) => crate::Error::io(path, io),
            other => image_error(path, format!("cannot decode EXR: {other}")),
        })?;
    let first = image
        .layer_data
        .first()
        .ok_or_else(|| image_error(path, "EXR has no parts"))?;
    let size = first.size;
    // prefix -> [(channel name, samples)] in the file's (sorted) order
    let mut groups: BTreeMap<String, Vec<(String, Vec<f32>)>> = BTreeMap::new();
    for layer in &image.layer_data {
        if layer.size != size {
            return Err(image_error(path, "EXR parts have different sizes"));
        }
        let part = layer.attributes.layer_name.as_ref().map(|t| t.to_string());
        for channel in &layer.channel_data.list {
            let full = match &part {
                Some(p) => format!("{p}.{}", channel.name),
                None => channel.name.to_string(),
            };
            let (prefix, name) = match full.rfind('.') {
                Some(i) => (full[..i].to_string(), full[i + 1..].to_string()),
                None => (String::new(), full.clone()),
            };
            let samples: Vec<f32> = channel.sample_data.values_as_f32().collect();
            groups.entry(prefix).or_default().push((name, samples));
        }
    }
    // The file stores channels alphabetically; present R, G, B, A first, in that order.
    let rank = |c: &str| {
        ["R", "G", "B", "A"]
            .iter()
            .position(|n| *n == c)
            .unwrap_or(4)
    };
    for chans in groups.values_mut() {
        chans.sort_by(|(a, _), (b, _)| (rank(a), a).cmp(&(rank(b), b)));
    }
    let (w, h) = (size.0 as u32, size.1 as u32);
    let to_aov = |name: &str, chans: &[(String, Vec<f32>)]| {
        let n = chans.len();
        let count = size.0 * size.1;
        let mut data = vec![0.0; count * n];
        for (c, (_, samples)) in chans.iter().enumerate() {
            for (i, v) in samples.iter().enumerate() {
                data[i * n + c] = *v;
            }
        }
        Aov {
            name: name.to_string(),
            channels: chans.iter().map(|(c, _)| c.clone()).collect(),
            data,
        }
    };
    let beauty_key = if groups.contains_key("") {
        Some(String::new())
    } else {
        // Files from other tools may put the beauty in a named part only.
        groups
            .iter()
            .find(|(_, ch)| {
                ["R", "G", "B"]
                    .iter()
                    .all(|n| ch.iter().any(|(c, _)| c == n))
            })
            .map(|(k, _)| k.clone())
    };
    let beauty_key =
        beauty_key.ok_or_else(|| image_error(path, "EXR has no R,G,B (or Y) beauty channels"))?;
    let beauty_chans = groups.remove(&beauty_key).expect("key exists");
    let keep: Vec<(String, Vec<f32>)> = beauty_chans
        .into_iter()
        .filter(|(c, _)| matches!(c.as_str(), "R" | "G" | "B" | "Y"))
        .collect();
    let beauty = to_aov("", &keep)
        .to_rgb(w, h)
        .ok_or_else(|| image_error(path, "EXR beauty needs channels R,G,B or Y"))?;
    let aovs = groups
        .iter()
        .map(|(name, chans)| to_aov(name, chans))
        .collect();
    Ok((beauty, aovs))
}
