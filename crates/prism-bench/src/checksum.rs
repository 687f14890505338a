//! The checksums of RAYS.md section 6, over per-pixel results in pixel order.

use super::rays::NO_HIT;

use prism_io::hash::{FNV_OFFSET, fnv1a_from as fnv1a};

/// One category's checksums.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checksum {
    /// Rays traced.
    pub rays: u64,
    /// Rays that hit (closest hit) or were occluded (shadow).
    pub hits: u64,
    /// Sum of the hit distances in pixel order, in f64 (closest hit only).
    pub sum_t: f64,
    /// Sum of the hit primIDs (closest hit only).
    pub sum_prim: u64,
    /// FNV-1a over one value per pixel.
    pub hash: u64,
}

/// Closest-hit checksums: `t` and `prim` per pixel; `active` says which pixels
/// have a ray (all when `None`). A pixel without a ray hashes as a miss.
pub fn checksum_hits(t: &[f32], prim: &[u32], active: Option<&[bool]>) -> Checksum {
    let mut c = Checksum { rays: 0, hits: 0, sum_t: 0.0, sum_prim: 0, hash: FNV_OFFSET };
    for (i, (&t, &p)) in t.iter().zip(prim).enumerate() {
        let has_ray = active.is_none_or(|a| a[i]);
        let p = if has_ray { p } else { NO_HIT };
        c.hash = fnv1a(c.hash, &p.to_le_bytes());
        if !has_ray {
            continue;
        }
        c.rays += 1;
        if p != NO_HIT {
            c.hits += 1;
            c.sum_prim += u64::from(p);
            c.sum_t += f64::from(t);
        }
    }
    c
}

/// Shadow checksums: one byte per pixel, 1 occluded, 0 not, 2 no ray.
pub fn checksum_occlusion(occluded: &[bool], active: &[bool]) -> Checksum {
    let mut c = Checksum { rays: 0, hits: 0, sum_t: 0.0, sum_prim: 0, hash: FNV_OFFSET };
    for (&occ, &act) in occluded.iter().zip(active) {
        let state = if act { u8::from(occ) } else { 2 };
        c.hash = fnv1a(c.hash, &[state]);
        if act {
            c.rays += 1;
            c.hits += u64::from(occ);
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_hash_four_little_endian_bytes_and_no_ray_as_a_miss() {
        let t = [1.5, f32::INFINITY, 2.0, 7.0];
        let prim = [3, NO_HIT, 0x01020304, 9];
        let active = [true, true, true, false];
        let c = checksum_hits(&t, &prim, Some(&active));
        let mut want = FNV_OFFSET;
        for p in [3u32, NO_HIT, 0x01020304, NO_HIT] {
            want = fnv1a(want, &p.to_le_bytes());
        }
        assert_eq!(c, Checksum { rays: 3, hits: 2, sum_t: 3.5, sum_prim: 3 + 0x01020304, hash: want });
        let all = checksum_hits(&t, &prim, None);
        assert_eq!((all.rays, all.hits, all.sum_t, all.sum_prim), (4, 3, 10.5, 12 + 0x01020304));
        assert_ne!(all.hash, c.hash);
    }

    #[test]
    fn occlusion_hashes_one_byte_per_pixel() {
        let c = checksum_occlusion(&[true, false, false, true], &[true, true, false, false]);
        assert_eq!((c.rays, c.hits), (2, 1));
        assert_eq!(c.hash, fnv1a(FNV_OFFSET, &[1, 0, 2, 2]));
    }

    #[test]
    fn sum_t_accumulates_in_f64_in_pixel_order() {
        // in f32 the small terms would vanish against the first
        let t = [16_777_216.0f32, 1.0, 1.0];
        let c = checksum_hits(&t, &[0, 1, 2], None);
        assert_eq!(c.sum_t, 16_777_218.0);
    }
}
