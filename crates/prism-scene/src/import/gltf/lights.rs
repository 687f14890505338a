//! `KHR_lights_punctual`: the document's `extensions.KHR_lights_punctual.lights`,
//! placed by a node's `extensions.KHR_lights_punctual.light` at the node's
//! origin, shining down its −Z (the node's scale does not change a light).
//!
//! The extension gives point and spot intensities in candela (lm/sr) and
//! directional ones in lux (lm/m²). Prism's lights take radiant intensity
//! (W/sr) and irradiance (W/m²), so each is divided by 683 lm/W, the
//! luminous efficacy of 555 nm light: what Blender's importer does by
//! default (its "Standard" lighting mode, `PBR_WATTS_TO_LUMENS`), so a
//! file renders as bright as in Cycles. `range` is not read: the lights fall
//! off as 1/d² without a cut-off, as Blender's lights do.

use super::Warnings;
use super::json::{Cx, Obj, R, element};
use crate::import::{ImportedLight, LightKind};
use serde_json::Value;

/// Lumens per watt: photometric to radiometric units (glTF's candela and lux to W/sr and W/m²).
pub const LUMENS_PER_WATT: f64 = 683.0;

/// The lights the scene's nodes place, in the order visited.
pub(super) struct Lights<'a> {
    cx: Cx<'a>,
    lights: &'a [Value],
    placed: Vec<ImportedLight>,
    ranged: usize,
}

impl<'a> Lights<'a> {
    /// The document's light list, if it has one.
    pub fn new(root: &Obj<'a>) -> R<Self> {
        let mut lights: &[Value] = &[];
        if let Some(ext) = root.opt_obj("extensions")?
            && let Some(k) = ext.opt_obj("KHR_lights_punctual")?
        {
            lights = k.array("lights")?;
        }
        Ok(Self { cx: root.cx, lights, placed: Vec::new(), ranged: 0 })
    }

    /// The light of `node` (named `name`, at world matrix `matrix`), if it has one.
    pub fn place(&mut self, node: &Obj, name: &str, matrix: [f32; 16]) -> R<()> {
        let Some(ext) = node.opt_obj("extensions")? else { return Ok(()) };
        let Some(k) = ext.opt_obj("KHR_lights_punctual")? else { return Ok(()) };
        let l = k.index("light", "extensions.KHR_lights_punctual.lights", self.lights.len())?;
        let light = element(self.cx, self.lights, l, "extensions.KHR_lights_punctual.lights")?;
        if light.has("range") {
            let range = light.opt_f64("range")?.unwrap_or(0.0);
            if range <= 0.0 {
                return Err(self.cx.at(&light.key_path("range"), format!("{range} must be greater than 0")));
            }
            self.ranged += 1;
        }
        let mut placed = read(&light)?;
        placed.node = name.to_owned();
        placed.matrix = matrix;
        self.placed.push(placed);
        Ok(())
    }

    pub fn finish(self, warn: &mut Warnings) -> Vec<ImportedLight> {
        warn.add_n(
            "light placement(s) with a range: range ignored (the light falls off as 1/d², as in Blender)",
            self.ranged,
        );
        self.placed
    }
}

/// One light of the list, not yet placed.
fn read(light: &Obj) -> R<ImportedLight> {
    let cx = light.cx;
    let color = light.opt_floats::<3>("color")?.unwrap_or([1.0; 3]);
    if let Some(k) = color.iter().position(|c| !(0.0..=1.0).contains(c)) {
        return Err(cx.at(&light.key_path(&format!("color[{k}]")), format!("{} must be from 0 to 1", color[k])));
    }
    let intensity = light.opt_f64("intensity")?.unwrap_or(1.0);
    if intensity < 0.0 {
        return Err(cx.at(&light.key_path("intensity"), format!("{intensity} must be at least 0")));
    }
    let kind = light.opt_str("type")?.ok_or_else(|| cx.at(&light.key_path("type"), "missing (required)"))?;
    let kind = match kind {
        "point" => LightKind::Point,
        "directional" => LightKind::Directional,
        "spot" => {
            let spot = light.opt_obj("spot")?;
            let angle = |key: &str, default: f64| -> R<f64> {
                Ok(match &spot {
                    Some(s) => s.opt_f64(key)?.unwrap_or(default),
                    None => default,
                })
            };
            let at = |key: &str| spot.as_ref().map_or_else(|| light.key_path("spot"), |s| s.key_path(key));
            let inner = angle("innerConeAngle", 0.0)?;
            let outer = angle("outerConeAngle", std::f64::consts::FRAC_PI_4)?;
            if !(outer > 0.0 && outer <= std::f64::consts::FRAC_PI_2) {
                return Err(cx.at(&at("outerConeAngle"), format!("{outer} radians must be above 0 and at most π/2")));
            }
            if !(0.0..outer).contains(&inner) {
                return Err(cx.at(
                    &at("innerConeAngle"),
                    format!("{inner} radians must be at least 0 and below outerConeAngle ({outer})"),
                ));
            }
            LightKind::Spot { inner: inner as f32, outer: outer as f32 }
        }
        other => {
            return Err(cx.at(
                &light.key_path("type"),
                format!("unknown light type {other:?}: expected \"point\", \"spot\" or \"directional\""),
            ));
        }
    };
    let scale = intensity / LUMENS_PER_WATT;
    let intensity = color.map(|c| (c * scale) as f32);
    if intensity.iter().any(|x| !x.is_finite()) {
        return Err(cx.at(&light.key_path("intensity"), "overflows f32"));
    }
    let name = light.opt_str("name")?.unwrap_or_default().to_owned();
    Ok(ImportedLight { name, node: String::new(), kind, intensity, matrix: crate::import::IDENTITY })
}
