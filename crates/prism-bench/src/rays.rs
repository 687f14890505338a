//! The benchmark ray set of `../shared/bench/rays/RAYS.md` (contract v1), bit for bit.
//!
//! Every formula is evaluated in f64 in the order the contract writes it, left to
//! right, then rounded to f32 with `as f32`. Rust never contracts `a * b + c` into
//! a fused multiply-add, so this is the same arithmetic as the reference
//! `rayspec.cpp` built with `-ffp-contract=off`. Do not "simplify" an expression
//! here: reassociating it changes the last bit of some rays.

use prism::sampler::Pcg32;

/// One ray as the contract stores it: `org.x org.y org.z tnear dir.x dir.y dir.z tfar`.
pub type RayRecord = [f32; 8];

/// The primID of a miss, or of a pixel without a ray.
pub const NO_HIT: u32 = u32::MAX;

/// tan(22.5°): the f64 nearest √2 − 1, `0x1.a827999fcef32p-2`.
pub const TAN_HALF_FOV: f64 = 0.41421356237309503;

/// PCG32's default initial state; the stream is the pixel index.
pub const PCG_INIT_STATE: u64 = 0x853c49e6748fea9b;

/// The record of a pixel without a ray of some category (as the reference writes it).
pub const NO_RAY: RayRecord = [f32::NAN; 8];

/// Camera and light derived from the mesh (RAYS.md section 3).
#[derive(Clone, Debug, PartialEq)]
pub struct RaySpec {
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
    /// Lower corner of the box over the vertices that some triangle references.
    pub bmin: [f32; 3],
    /// Upper corner of that box.
    pub bmax: [f32; 3],
    /// `0.5 * (bmin + bmax)`.
    pub centre: [f64; 3],
    /// `bmax - bmin`.
    pub extent: [f64; 3],
    /// Length of the box diagonal.
    pub diag: f64,
    /// Eye distance from the centre along +z.
    pub dist: f64,
    /// The origin of every primary ray.
    pub eye: [f32; 3],
    /// The point light that shadow rays aim at.
    pub light: [f32; 3],
    /// Offset of secondary-ray origins along the facing normal.
    pub eps: f64,
}

impl RaySpec {
    /// The spec for a `width` × `height` image of the mesh; `None` when no
    /// triangle references a vertex (an empty mesh). Indices must be in range.
    pub fn new(positions: &[[f32; 3]], triangles: &[[u32; 3]], width: usize, height: usize) -> Option<Self> {
        let mut used = vec![false; positions.len()];
        for tri in triangles {
            for &v in tri {
                used[v as usize] = true;
            }
        }
        let mut bmin = [f32::INFINITY; 3];
        let mut bmax = [f32::NEG_INFINITY; 3];
        // `<` and `>` in vertex order, as the reference: with -0.0 and 0.0 the
        // first one seen stays.
        for (p, _) in positions.iter().zip(&used).filter(|(_, u)| **u) {
            for k in 0..3 {
                if p[k] < bmin[k] {
                    bmin[k] = p[k];
                }
                if p[k] > bmax[k] {
                    bmax[k] = p[k];
                }
            }
        }
        if !used.iter().any(|&u| u) {
            return None;
        }
        let centre: [f64; 3] = std::array::from_fn(|k| 0.5 * (f64::from(bmin[k]) + f64::from(bmax[k])));
        let extent: [f64; 3] = std::array::from_fn(|k| f64::from(bmax[k]) - f64::from(bmin[k]));
        let e = extent;
        let diag = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
        let half = 0.5 * if e[0] > e[1] { e[0] } else { e[1] };
        let dist = 1.2 * half / TAN_HALF_FOV;
        let c = centre;
        Some(Self {
            width,
            height,
            bmin,
            bmax,
            centre,
            extent,
            diag,
            dist,
            eye: [c[0] as f32, c[1] as f32, (c[2] + dist) as f32],
            light: [(c[0] + 0.5 * diag) as f32, (c[1] + 1.0 * diag) as f32, (c[2] + 1.0 * diag) as f32],
            eps: 1e-4 * diag,
        })
    }

    /// Number of pixels, which is the length of every per-pixel array.
    pub fn pixels(&self) -> usize {
        self.width * self.height
    }

    /// The primary ray of pixel `(x, y)`, `y = 0` the top row (section 4).
    pub fn primary(&self, x: usize, y: usize) -> RayRecord {
        let (w, h) = (self.width as f64, self.height as f64);
        let a = (x as f64 + 0.5) / w;
        let b = (y as f64 + 0.5) / h;
        let sx = (2.0 * a - 1.0) * TAN_HALF_FOV * (w / h);
        let sy = (1.0 - 2.0 * b) * TAN_HALF_FOV;
        let len = (sx * sx + sy * sy + 1.0).sqrt();
        let [ox, oy, oz] = self.eye;
        [ox, oy, oz, 0.0, (sx / len) as f32, (sy / len) as f32, (-1.0 / len) as f32, f32::INFINITY]
    }

    /// All primary rays, index `y * width + x`.
    pub fn primary_rays(&self) -> Vec<RayRecord> {
        let mut rays = Vec::with_capacity(self.pixels());
        for y in 0..self.height {
            for x in 0..self.width {
                rays.push(self.primary(x, y));
            }
        }
        rays
    }

    /// The shadow and bounce rays of pixel `pixel`, whose primary ray `primary`
    /// hit the triangle with vertices `tri` (section 5). `None` for a degenerate
    /// or edge-on triangle; the shadow ray is `None` where the surface faces
    /// away from the light.
    pub fn secondary(&self, pixel: usize, primary: &RayRecord, tri: [[f32; 3]; 3]) -> Option<Secondary> {
        let o = [f64::from(primary[0]), f64::from(primary[1]), f64::from(primary[2])];
        let d = [f64::from(primary[4]), f64::from(primary[5]), f64::from(primary[6])];
        let [p0, p1, p2] = tri.map(|p| p.map(f64::from));
        let e1 = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
        let e2 = [p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]];
        let n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
        let nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        let den = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
        if nn == 0.0 || den == 0.0 {
            return None;
        }
        let t = ((p0[0] - o[0]) * n[0] + (p0[1] - o[1]) * n[1] + (p0[2] - o[2]) * n[2]) / den;
        let p = [o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]];
        let l = nn.sqrt();
        let mut u = [n[0] / l, n[1] / l, n[2] / l];
        if den > 0.0 {
            u = [-u[0], -u[1], -u[2]];
        }
        let eps = self.eps;
        let org = [(p[0] + eps * u[0]) as f32, (p[1] + eps * u[1]) as f32, (p[2] + eps * u[2]) as f32];

        let l3 = self.light.map(f64::from);
        let lit = (l3[0] - p[0]) * u[0] + (l3[1] - p[1]) * u[1] + (l3[2] - p[2]) * u[2];
        let shadow = (lit > 0.0).then(|| {
            let v = [l3[0] - f64::from(org[0]), l3[1] - f64::from(org[1]), l3[2] - f64::from(org[2])];
            let dl = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            [org[0], org[1], org[2], 0.0, (v[0] / dl) as f32, (v[1] / dl) as f32, (v[2] / dl) as f32, dl as f32]
        });

        let mut rng = Pcg32::new(PCG_INIT_STATE, pixel as u64);
        let (x, y, r2) = loop {
            let x = 2.0 * rng.next_f64() - 1.0;
            let y = 2.0 * rng.next_f64() - 1.0;
            let r2 = x * x + y * y;
            if r2 < 1.0 {
                break (x, y, r2);
            }
        };
        let z = (1.0 - r2).sqrt();
        let s = 1.0f64.copysign(u[2]);
        let a = -1.0 / (s + u[2]);
        let b = u[0] * u[1] * a;
        let tt = [1.0 + s * u[0] * u[0] * a, s * b, -s * u[0]];
        let bb = [b, s + u[1] * u[1] * a, -u[1]];
        let bounce = [
            org[0],
            org[1],
            org[2],
            0.0,
            (x * tt[0] + y * bb[0] + z * u[0]) as f32,
            (x * tt[1] + y * bb[1] + z * u[1]) as f32,
            (x * tt[2] + y * bb[2] + z * u[2]) as f32,
            f32::INFINITY,
        ];
        Some(Secondary { shadow, bounce })
    }

    /// Every pixel's secondary rays from the primary result `prim` (a primID or
    /// [`NO_HIT`] per pixel).
    pub fn secondary_rays(
        &self,
        positions: &[[f32; 3]],
        triangles: &[[u32; 3]],
        primary: &[RayRecord],
        prim: &[u32],
    ) -> SecondaryRays {
        let n = primary.len();
        let mut out = SecondaryRays {
            shadow: vec![NO_RAY; n],
            bounce: vec![NO_RAY; n],
            shadow_active: vec![false; n],
            bounce_active: vec![false; n],
            n_shadow: 0,
            n_bounce: 0,
        };
        for (i, (ray, &p)) in primary.iter().zip(prim).enumerate() {
            if p == NO_HIT {
                continue;
            }
            let tri = triangles[p as usize].map(|v| positions[v as usize]);
            let Some(s) = self.secondary(i, ray, tri) else { continue };
            if let Some(shadow) = s.shadow {
                out.shadow[i] = shadow;
                out.shadow_active[i] = true;
                out.n_shadow += 1;
            }
            out.bounce[i] = s.bounce;
            out.bounce_active[i] = true;
            out.n_bounce += 1;
        }
        out
    }
}

/// One pixel's secondary rays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Secondary {
    /// Toward the light, if the surface faces it.
    pub shadow: Option<RayRecord>,
    /// Cosine-distributed about the facing normal.
    pub bounce: RayRecord,
}

/// The secondary rays of every pixel, [`NO_RAY`] where a pixel has none.
#[derive(Clone, Debug, PartialEq)]
pub struct SecondaryRays {
    /// Shadow rays (occlusion queries).
    pub shadow: Vec<RayRecord>,
    /// Diffuse bounce rays (closest hit).
    pub bounce: Vec<RayRecord>,
    /// Which pixels have a shadow ray.
    pub shadow_active: Vec<bool>,
    /// Which pixels have a bounce ray.
    pub bounce_active: Vec<bool>,
    /// Number of shadow rays.
    pub n_shadow: usize,
    /// Number of bounce rays.
    pub n_bounce: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bits3(v: [f32; 3]) -> [u32; 3] {
        v.map(f32::to_bits)
    }

    #[test]
    fn pcg32_matches_the_reference_vectors() {
        // RAYS.md section 8; the first is pcg32-demo's output.
        let cases: [(u64, u64, &[u32]); 3] = [
            (42, 54, &[0xa15c02b7, 0x7b47f409, 0xba1d3330, 0x83d2f293, 0xbfa4784b, 0xcbed606e]),
            (PCG_INIT_STATE, 0, &[0x69c87837, 0x6694bd1c, 0xa37b7ac6, 0x572d246c]),
            (PCG_INIT_STATE, 1, &[0x73c29fdb, 0xfbaa1ff7, 0xdb022af6, 0x12d7398c]),
        ];
        for (state, seq, want) in cases {
            let mut rng = Pcg32::new(state, seq);
            let got: Vec<u32> = (0..want.len()).map(|_| rng.next_u32()).collect();
            assert_eq!(got, want, "pcg32({state:#x}, {seq})");
        }
    }

    #[test]
    fn uniform_is_exact_and_below_one() {
        let mut a = Pcg32::new(PCG_INIT_STATE, 7);
        let mut b = a;
        for _ in 0..1000 {
            let u = a.next_f64();
            assert!((0.0..1.0).contains(&u));
            assert_eq!(u * 4294967296.0, f64::from(b.next_u32()));
        }
    }

    #[test]
    fn tan_half_fov_is_the_contract_constant() {
        assert_eq!(TAN_HALF_FOV.to_bits(), 0x3fda827999fcef32);
    }

    type Mesh = (Vec<[f32; 3]>, Vec<[u32; 3]>);

    /// `v` and `f` lines of an OBJ file (what RAYS.md section 2 reads), or
    /// `None` when the shared data is not checked out beside this repository.
    fn shared_obj(rel: &str) -> Option<Mesh> {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared").join(rel);
        let Ok(text) = std::fs::read_to_string(&path) else {
            eprintln!("skipped: {} is missing", path.display());
            return None;
        };
        let (mut p, mut t) = (Vec::new(), Vec::new());
        for line in text.lines() {
            let w: Vec<&str> = line.split_whitespace().collect();
            match w.first() {
                Some(&"v") => p.push([1, 2, 3].map(|k| w[k].parse::<f32>().unwrap())),
                Some(&"f") => {
                    let idx: Vec<u32> =
                        w[1..].iter().map(|g| g.split('/').next().unwrap().parse::<u32>().unwrap() - 1).collect();
                    t.extend((1..idx.len() - 1).map(|j| [idx[0], idx[j], idx[j + 1]]));
                }
                _ => {}
            }
        }
        Some((p, t))
    }

    #[test]
    fn the_bunny_gives_the_contract_test_vectors() {
        let Some((p, t)) = shared_obj("data/bunny/stanford-bunny.obj") else { return };
        // the importer the command uses reads the same numbers
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/bunny/stanford-bunny.obj");
        let m = crate::read_mesh(&path).unwrap();
        assert!(m.positions == p && m.triangles == t, "read_mesh_raw differs from RAYS.md section 2");
        let s = RaySpec::new(&p, &t, 1024, 1024).unwrap();
        let f = |x: &str| x.parse::<f32>().unwrap();
        assert_eq!(s.bmin, [f("-0.0946900025"), f("0.0329869986"), f("-0.0618739985")]);
        assert_eq!(s.bmax, [f("0.061009001"), f("0.187321007"), f("0.0588000007")]);
        let g = |x: &str| x.parse::<f64>().unwrap();
        assert_eq!(s.diag, g("0.25024663835335592"));
        assert_eq!(s.dist, g("0.22553438752097035"));
        assert_eq!(s.eps, g("2.5024663835335595e-05"));
        assert_eq!(bits3(s.eye), [0xbc89f517, 0x3de1986c, 0x3e655f92]);
        assert_eq!(bits3(s.light), [0x3dddc362, 0x3eb8866f, 0x3e7eadbd]);
        let dir = |r: RayRecord| bits3([r[4], r[5], r[6]]);
        assert_eq!(dir(s.primary(0, 0)), [0xbeb6dbf2, 0x3eb6dbf2, 0xbf5cf240]);
        assert_eq!(dir(s.primary(512, 512)), [0x39d413cb, 0xb9d413cb, 0xbf7ffffd]);
        type Want = (usize, u32, [u32; 3], [u32; 3], u32, [u32; 3]);
        let cases: [Want; 2] = [
            (
                524800,
                10868,
                [0xbc8964e5, 0x3de1771a, 0x3d28eecb],
                [0x3eb7cff1, 0x3f37f5c5, 0x3f18790c],
                0x3eb258be,
                [0xbf123903, 0x3f0d8ebc, 0x3f1b4b64],
            ),
            (
                122350,
                14872,
                [0xbca5888d, 0x3e3e8b2b, 0xbc76d4ce],
                [0x3ec0c301, 0x3f02c2c2, 0x3f45dc03],
                0x3eaebce0,
                [0x3da7e5c7, 0x3f0a63b6, 0x3f565862],
            ),
        ];
        for (pixel, prim, org, shadow_dir, tfar, bounce_dir) in cases {
            let primary = s.primary(pixel % 1024, pixel / 1024);
            let sec = s.secondary(pixel, &primary, t[prim as usize].map(|v| p[v as usize])).unwrap();
            let sh = sec.shadow.unwrap();
            assert_eq!(bits3([sh[0], sh[1], sh[2]]), org, "pixel {pixel} shadow origin");
            assert_eq!(dir(sh), shadow_dir, "pixel {pixel} shadow direction");
            assert_eq!((sh[3], sh[7].to_bits()), (0.0, tfar), "pixel {pixel} shadow tnear, tfar");
            let b = sec.bounce;
            assert_eq!(bits3([b[0], b[1], b[2]]), org, "pixel {pixel} bounce origin");
            assert_eq!(dir(b), bounce_dir, "pixel {pixel} bounce direction");
            assert_eq!((b[3], b[7]), (0.0, f32::INFINITY));
        }
    }

    /// A unit square in z = 0 made of two triangles, plus an unused far vertex.
    fn square() -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
        let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [100.0, -5.0, 9.0]];
        (p, vec![[0, 1, 2], [0, 2, 3]])
    }

    #[test]
    fn the_box_ignores_unreferenced_vertices() {
        let (p, t) = square();
        let s = RaySpec::new(&p, &t, 16, 16).unwrap();
        assert_eq!((s.bmin, s.bmax), ([0.0; 3], [1.0, 1.0, 0.0]));
        assert_eq!(s.centre, [0.5, 0.5, 0.0]);
        assert_eq!(s.diag, 2f64.sqrt());
        assert_eq!(s.dist, 1.2 * 0.5 / TAN_HALF_FOV);
        assert_eq!(s.eye, [0.5, 0.5, s.dist as f32]);
        assert_eq!(s.light, [(0.5 + 0.5 * s.diag) as f32, (0.5 + s.diag) as f32, s.diag as f32]);
        assert_eq!(s.eps, 1e-4 * 2f64.sqrt());
        assert_eq!(RaySpec::new(&p, &[], 16, 16), None);
    }

    #[test]
    fn primary_rays_are_unit_symmetric_and_in_pixel_order() {
        let (p, t) = square();
        let s = RaySpec::new(&p, &t, 32, 32).unwrap();
        let rays = s.primary_rays();
        assert_eq!(rays.len(), 32 * 32);
        for y in 0..32 {
            for x in 0..32 {
                let r = rays[y * 32 + x];
                assert_eq!(r, s.primary(x, y));
                assert_eq!(&r[..4], &[s.eye[0], s.eye[1], s.eye[2], 0.0]);
                assert_eq!(r[7], f32::INFINITY);
                let len = (r[4] * r[4] + r[5] * r[5] + r[6] * r[6]).sqrt();
                assert!((len - 1.0).abs() < 1e-6);
                // x to the right, y down; mirror pixels give mirrored directions
                let m = rays[(31 - y) * 32 + (31 - x)];
                assert_eq!((m[4], m[5], m[6]), (-r[4], -r[5], r[6]));
            }
        }
        assert!(rays[0][4] < 0.0 && rays[0][5] > 0.0, "pixel 0 is the top left");
    }

    #[test]
    fn secondary_rays_leave_the_facing_side() {
        let (p, t) = square();
        let s = RaySpec::new(&p, &t, 16, 16).unwrap();
        let ray = s.primary(8, 8);
        let tri = t[0].map(|v| p[v as usize]);
        let sec = s.secondary(8 * 16 + 8, &ray, tri).unwrap();
        // the camera looks down -z at the square: the facing normal is +z
        let b = sec.bounce;
        assert!(b[2] > 0.0 && (f64::from(b[2]) - s.eps).abs() < 1e-9, "origin offset by eps: {b:?}");
        assert!(b[6] > 0.0, "bounce goes back up: {b:?}");
        let sh = sec.shadow.expect("the light is in front");
        assert_eq!(&sh[..3], &b[..3]);
        let to_light = [s.light[0] - sh[0], s.light[1] - sh[1], s.light[2] - sh[2]];
        let dl = (to_light.iter().map(|c| c * c).sum::<f32>()).sqrt();
        assert!((sh[7] - dl).abs() < 1e-5 * dl);
        // a degenerate triangle gives no secondary rays
        assert_eq!(s.secondary(0, &ray, [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]), None);
        // the winding does not matter: the normal faces the incoming ray
        let flipped = [tri[0], tri[2], tri[1]];
        assert_eq!(s.secondary(8 * 16 + 8, &ray, flipped).unwrap().bounce, b);
    }

    #[test]
    fn pixels_without_a_hit_get_no_secondary_rays() {
        let (p, t) = square();
        let s = RaySpec::new(&p, &t, 16, 16).unwrap();
        let rays = s.primary_rays();
        let mut prim = vec![NO_HIT; rays.len()];
        prim[5] = 1;
        let sec = s.secondary_rays(&p, &t, &rays, &prim);
        assert_eq!((sec.n_shadow, sec.n_bounce), (1, 1));
        assert!(sec.bounce_active[5] && sec.shadow_active[5]);
        assert_eq!(sec.bounce.iter().filter(|r| r[0].is_nan()).count(), 255);
        assert_eq!(sec.bounce[5], s.secondary(5, &rays[5], t[1].map(|v| p[v as usize])).unwrap().bounce);
    }
}
