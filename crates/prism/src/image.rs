//! Images in linear RGB and their 8-bit sRGB encoding, with an optional
//! exposure and tone curve for 8-bit outputs.

use crate::math::Color;

/// A linear RGB image, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` pixels, row-major from the top.
    pub pixels: Vec<Color>,
}

impl Image {
    /// A black image.
    pub fn new(width: u32, height: u32) -> Self {
        Self { width, height, pixels: vec![Color::ZERO; width as usize * height as usize] }
    }

    /// The pixel at column `x`, row `y`.
    pub fn get(&self, x: u32, y: u32) -> Color {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// 8-bit sRGB bytes (RGB, row-major): clamp to [0, 1], encode, round.
    pub fn to_srgb8(&self) -> Vec<u8> {
        self.pixels.iter().flat_map(|c| c.to_array().map(srgb8)).collect()
    }

    /// 8-bit sRGB bytes (RGB, row-major) after an exposure and a tone curve:
    /// each linear value is multiplied by `2^exposure_stops`, mapped by `map`
    /// (per channel) and then encoded as [`srgb8`] does. `ToneMap::Clamp` with
    /// 0 stops gives exactly [`Image::to_srgb8`].
    pub fn to_srgb8_mapped(&self, map: ToneMap, exposure_stops: f32) -> Vec<u8> {
        let scale = exposure_stops.exp2();
        self.pixels.iter().flat_map(|c| c.to_array().map(|v| srgb8(map.apply(v * scale)))).collect()
    }
}

/// A tone curve from linear scene values to display values in [0, 1], applied
/// to each channel on its own before the sRGB encoding of 8-bit outputs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ToneMap {
    /// Clamp to [0, 1]: values above 1 saturate (the default, and what
    /// [`Image::to_srgb8`] does).
    #[default]
    Clamp,
    /// Reinhard's simple operator `x / (1 + x)`, per channel: 1 maps to 0.5
    /// and nothing ever saturates.
    Reinhard,
    /// Narkowicz's 2015 fit of the ACES filmic curve,
    /// `x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)`, clamped to [0, 1]
    /// (as published, without the 0.6 pre-exposure; it reaches 1 at x ≈ 7.2).
    Filmic,
}

impl crate::settings::Named for ToneMap {
    const WHAT: &'static str = "tone map";
    const ALL: &'static [Self] = &[ToneMap::Clamp, ToneMap::Reinhard, ToneMap::Filmic];
    fn name(self) -> &'static str {
        match self {
            ToneMap::Clamp => "clamp",
            ToneMap::Reinhard => "reinhard",
            ToneMap::Filmic => "filmic",
        }
    }
}
crate::settings::named_text!(ToneMap);

impl ToneMap {
    /// The curve at the linear value `x`: negative values and NaN give 0,
    /// +∞ gives the curve's white.
    #[inline]
    pub fn apply(self, x: f32) -> f32 {
        if x.is_nan() || x <= 0.0 {
            return 0.0;
        }
        match self {
            ToneMap::Clamp => x.min(1.0),
            ToneMap::Reinhard if x.is_infinite() => 1.0,
            ToneMap::Reinhard => x / (1.0 + x),
            ToneMap::Filmic if x.is_infinite() => 1.0,
            ToneMap::Filmic => (x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)).min(1.0),
        }
    }
}

/// The sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
#[inline]
pub fn linear_to_srgb(v: f32) -> f32 {
    if v <= 0.003_130_8 { 12.92 * v } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 }
}

/// Its inverse.
#[inline]
pub fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.040_45 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
}

/// A linear value clamped, encoded and rounded to 8 bits; NaN gives 0.
#[inline]
pub fn srgb8(v: f32) -> u8 {
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    (linear_to_srgb(v) * 255.0 + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_and_known_values() {
        assert_eq!(srgb8(0.0), 0);
        assert_eq!(srgb8(1.0), 255);
        assert_eq!(srgb8(2.0), 255);
        assert_eq!(srgb8(-1.0), 0);
        assert_eq!(srgb8(f32::NAN), 0);
        assert_eq!(srgb8(0.5), 188);
        for i in 0..=255 {
            let v = i as f32 / 255.0;
            assert!((linear_to_srgb(srgb_to_linear(v)) - v).abs() < 1e-5);
        }
    }

    const MAPS: [ToneMap; 3] = [ToneMap::Clamp, ToneMap::Reinhard, ToneMap::Filmic];

    /// Values from 0 to 64 in small steps, plus the odd ones.
    fn ramp() -> Vec<f32> {
        let mut v: Vec<f32> = (0..=6400).map(|i| i as f32 / 100.0).collect();
        v.extend([-1.0, f32::NAN, f32::INFINITY, 1e30]);
        v
    }

    #[test]
    fn curves_are_monotone_and_stay_in_the_unit_interval() {
        for map in MAPS {
            let mut prev = 0.0;
            for i in 0..=6400 {
                let y = map.apply(i as f32 / 100.0);
                assert!((0.0..=1.0).contains(&y), "{map:?}({i}/100) = {y}");
                assert!(y >= prev, "{map:?} decreases at {i}/100: {prev} then {y}");
                prev = y;
            }
            assert_eq!(map.apply(0.0), 0.0, "{map:?}");
            assert_eq!(map.apply(-1.0), 0.0, "{map:?}");
            assert_eq!(map.apply(f32::NAN), 0.0, "{map:?}");
            assert_eq!(map.apply(f32::INFINITY), 1.0, "{map:?}");
            assert_eq!(map.apply(1e30), 1.0, "{map:?}");
        }
        // Only the Reinhard curve never saturates.
        assert!(ToneMap::Reinhard.apply(64.0) < 1.0);
        assert_eq!(ToneMap::Filmic.apply(8.0), 1.0);
    }

    #[test]
    fn reinhard_maps_one_to_a_half_and_filmic_follows_its_formula() {
        assert_eq!(ToneMap::Reinhard.apply(1.0), 0.5);
        assert_eq!(ToneMap::Reinhard.apply(3.0), 0.75);
        // At x = 1 the ACES fit is 2.54 / 3.16.
        assert!((ToneMap::Filmic.apply(1.0) - 2.54 / 3.16).abs() < 1e-6);
        // Filmic keeps the mid-tones brighter than Reinhard does.
        assert!(ToneMap::Filmic.apply(0.5) > ToneMap::Reinhard.apply(0.5));
    }

    fn ramp_image() -> Image {
        let v = ramp();
        let pixels: Vec<Color> = v.chunks(3).filter(|c| c.len() == 3).map(|c| Color::new(c[0], c[1], c[2])).collect();
        Image { width: pixels.len() as u32, height: 1, pixels }
    }

    #[test]
    fn clamp_at_zero_stops_is_to_srgb8_bit_for_bit() {
        let img = ramp_image();
        assert_eq!(img.to_srgb8_mapped(ToneMap::Clamp, 0.0), img.to_srgb8());
        assert_eq!(img.to_srgb8_mapped(ToneMap::default(), 0.0), img.to_srgb8());
    }

    #[test]
    fn one_stop_of_exposure_doubles_the_linear_values() {
        let img = ramp_image();
        let doubled = Image { pixels: img.pixels.iter().map(|&c| c * 2.0).collect(), ..img.clone() };
        for map in MAPS {
            assert_eq!(img.to_srgb8_mapped(map, 1.0), doubled.to_srgb8_mapped(map, 0.0), "{map:?}");
            let halved = Image { pixels: img.pixels.iter().map(|&c| c * 0.5).collect(), ..img.clone() };
            assert_eq!(img.to_srgb8_mapped(map, -1.0), halved.to_srgb8_mapped(map, 0.0), "{map:?}");
        }
        // Reinhard: 0.5 at +1 stop is 1 → 0.5 → sRGB 188.
        let grey = Image { width: 1, height: 1, pixels: vec![Color::splat(0.5)] };
        assert_eq!(grey.to_srgb8_mapped(ToneMap::Reinhard, 1.0), [188; 3]);
    }
}
