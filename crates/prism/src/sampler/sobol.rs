//! The shuffled, Owen-scrambled 2-D Sobol sequence (Burley 2020): the
//! direction-number tables, the Laine–Karras scramble and the shuffle.

use crate::math::Vec2;

/// Sample indices are shuffled within the first 2^20 (= `MAX_SPP`): for
/// indices below that, the scramble's higher bits are a constant, and
/// dropping them keeps it a permutation.
const INDEX_MASK: u32 = (1 << 20) - 1;

/// The sample index (given bit-reversed) shuffled within the first
/// [`INDEX_MASK`] + 1 by the low half of hash `h`: the Sobol point a sample
/// takes in a dimension.
#[inline(always)]
pub(crate) fn shuffle(index_rev: u32, h: u64) -> u32 {
    laine_karras(index_rev, h as u32).reverse_bits() & INDEX_MASK
}

/// Point `index` of the shuffled, Owen-scrambled 2-D Sobol sequence with hash `h`.
#[inline]
pub(crate) fn sobol_pair(index: u32, h: u64) -> Vec2 {
    sobol_pair_rev(index.reverse_bits(), h)
}

/// [`sobol_pair`] of the index given bit-reversed. Written so that only
/// three bit reversals remain (they are a dozen instructions each on x86):
/// `owen_scramble(v) = reverse(LK(reverse(v)))`, and the second coordinate
/// is looked up already reversed.
#[inline]
pub(crate) fn sobol_pair_rev(index_rev: u32, h: u64) -> Vec2 {
    let shuffled = shuffle(index_rev, h);
    let b = shuffled.to_le_bytes();
    let t = &SOBOL_BYTES_REV;
    let y_rev = t[0][b[0] as usize] ^ t[1][b[1] as usize] ^ t[2][b[2] as usize] ^ t[3][b[3] as usize];
    let (sx, sy) = ((h >> 32) as u32, (h.wrapping_mul(0xd6e8_feb8_6659_fd93) >> 32) as u32);
    // x = reverse(shuffled), so its scramble is reverse(LK(shuffled)).
    Vec2::new(to_unit(laine_karras(shuffled, sx).reverse_bits()), to_unit(laine_karras(y_rev, sy).reverse_bits()))
}

/// Direction numbers of Sobol dimension 2: v_0 = 2^31, v_k = v_{k-1} ^ (v_{k-1} >> 1).
pub(crate) const fn directions() -> [u32; 32] {
    let mut v = [0u32; 32];
    v[0] = 1 << 31;
    let mut k = 1;
    while k < 32 {
        v[k] = v[k - 1] ^ (v[k - 1] >> 1);
        k += 1;
    }
    v
}

/// The XOR of the direction numbers selected by each byte value, for each of
/// the index's four bytes.
const fn byte_tables() -> [[u32; 256]; 4] {
    let v = directions();
    let mut t = [[0u32; 256]; 4];
    let mut b = 0;
    while b < 4 {
        let mut x = 0;
        while x < 256 {
            let mut y = 0u32;
            let mut bit = 0;
            while bit < 8 {
                if x & (1 << bit) != 0 {
                    y ^= v[b * 8 + bit];
                }
                bit += 1;
            }
            t[b][x] = y;
            x += 1;
        }
        b += 1;
    }
    t
}

pub(crate) static SOBOL_BYTES: [[u32; 256]; 4] = byte_tables();

/// [`SOBOL_BYTES`] with every entry bit-reversed.
static SOBOL_BYTES_REV: [[u32; 256]; 4] = {
    let mut t = byte_tables();
    let mut b = 0;
    while b < 4 {
        let mut x = 0;
        while x < 256 {
            t[b][x] = t[b][x].reverse_bits();
            x += 1;
        }
        b += 1;
    }
    t
};

/// The first two dimensions of the Sobol sequence as 32-bit fractions: the
/// van der Corput sequence and the (0,2)-sequence's second coordinate.
#[inline]
pub fn sobol2(index: u32) -> (u32, u32) {
    let b = index.to_le_bytes();
    let t = &SOBOL_BYTES;
    let y = t[0][b[0] as usize] ^ t[1][b[1] as usize] ^ t[2][b[2] as usize] ^ t[3][b[3] as usize];
    (index.reverse_bits(), y)
}

/// Nested uniform (Owen) scrambling of a base-2 fraction by the hash of Laine
/// and Karras with Vegdahl's constants, on the bit-reversed value.
#[inline]
pub fn owen_scramble(v: u32, seed: u32) -> u32 {
    laine_karras(v.reverse_bits(), seed).reverse_bits()
}

/// The Laine–Karras permutation: each bit is flipped by a hash of the bits
/// below it (an Owen scramble of the bit-reversed value).
#[inline]
pub(crate) fn laine_karras(mut x: u32, seed: u32) -> u32 {
    x ^= x.wrapping_mul(0x3d20_adea);
    x = x.wrapping_add(seed);
    x = x.wrapping_mul((seed >> 16) | 1);
    x ^= x.wrapping_mul(0x0552_6c56);
    x ^= x.wrapping_mul(0x53a2_2864);
    x
}

#[inline]
pub(crate) fn to_unit(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / 16_777_216.0)
}
