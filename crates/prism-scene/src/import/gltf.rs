//! glTF 2.0 reader: `.gltf` (external `.bin` files or base64 data URIs) and `.glb`.
//!
//! It reads the default scene (else scene 0, else every root node), walks the
//! node hierarchy composing transforms (`matrix`, or `T·R·S`; parent × child),
//! and makes one [`MeshData`] per triangle primitive of each mesh the scene
//! places, with one [`Instance`] per (node, primitive): a mesh used by three
//! nodes is read once and placed three times. Triangle strips and fans become
//! triangles; points and lines are skipped with a warning. Texture coordinates
//! (`TEXCOORD_0` and `TEXCOORD_1`) are flipped to v up (`v' = 1 − v`); vertex colours (`COLOR_0`) and tangents
//! (`TANGENT`, else MikkTSpace's where the material has a normal map:
//! `tangents.rs`) are read (`attributes.rs`). Materials are mapped as
//! `material.rs` documents.
//!
//! The JSON is parsed with serde_json and walked by hand so every refusal names
//! its JSON path (`meshes[0].primitives[1].indices`, `accessors[3]`,
//! `buffers[0].uri`); GLB structure errors name a byte offset. Every buffer view
//! and accessor is bounds-checked before it is read, and no vector is sized from
//! a count the file has not backed with bytes.

mod accessor;
mod attributes;
mod camera;
mod container;
mod draco;
mod extensions;
mod json;
mod layers;
mod lights;
mod material;
mod meshopt;
mod primitive;
mod sampler;
mod tangents;

use super::{ImportError, ImportedScene, Instance, Location, MeshData};
use accessor::{Accessor, Tables};
use json::{Cx, Obj, R, element};
use material::Images;
use primitive::Geometry;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// More placements than this is an absurd count (a small file can multiply a
/// mesh of many primitives by many nodes).
const MAX_INSTANCES: usize = 1 << 24;

/// Placements a document may make per byte of its JSON (plus
/// [`INSTANCES_FREE`]): each is about 100 bytes, so a small file that places
/// a mesh of many primitives at many nodes is refused before it can take
/// gigabytes, while real instancing (many nodes, few primitives) fits easily.
const INSTANCES_PER_BYTE: usize = 16;

/// Placements any document may make beyond that.
const INSTANCES_FREE: usize = 1 << 16;

/// Reads a `.gltf` or `.glb` file into meshes, materials and instances.
pub fn read_gltf(path: &Path) -> Result<ImportedScene, ImportError> {
    super::read_as(path, super::MeshFormat::Gltf, &super::ReadOptions::default())
}

/// Parses a `.gltf` or `.glb` file already in memory; `path` names it in
/// errors, says whether it is GLB (by extension, or by the `glTF` magic), and
/// its folder is where external buffers and images are read from.
pub fn parse_gltf(bytes: &[u8], path: &Path) -> Result<ImportedScene, ImportError> {
    let cx = Cx { file: path };
    let is_glb = bytes.starts_with(b"glTF") || path.extension().is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    let (text, glb_offset, bin) = if is_glb {
        let glb = container::split_glb(cx, bytes)?;
        (glb.json, Some(glb.json_offset), glb.bin)
    } else {
        (bytes, None, None)
    };
    let document = parse_json(cx, text, glb_offset)?;
    let Value::Object(map) = &document else {
        return Err(cx.located(Location::File, "the glTF JSON is not an object"));
    };
    let root = Obj { map, path: String::new(), cx };
    check_asset(&root)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let (buffers, files) = container::load_buffers(cx, root.array("buffers")?, dir, bin, meshopt::used(&root)?)?;
    let views = root.array("bufferViews")?;
    let decoded: Vec<std::cell::OnceCell<Vec<u8>>> = views.iter().map(|_| std::cell::OnceCell::new()).collect();
    let tables = Tables::new(cx, root.array("accessors")?, views, &buffers, &decoded);
    let images = Images {
        textures: root.array("textures")?,
        images: root.array("images")?,
        samplers: root.array("samplers")?,
        dir,
    };
    let meshes = root.array("meshes")?;
    let mut reader = Reader {
        tables,
        images,
        meshes,
        materials: root.array("materials")?,
        out: ImportedScene::default(),
        mesh_cache: vec![None; meshes.len()],
        json_bytes: text.len(),
        material_map: BTreeMap::new(),
        texcoords: Vec::new(),
        warn: Warnings::default(),
    };
    for (name, instead) in extensions::ignored_used(&root)? {
        reader.warn.extension_listed(&name, instead);
    }
    reader.read_scene(&root)?;
    let Reader { mut out, warn, .. } = reader;
    out.warnings = warn.finish();
    out.files = files;
    Ok(out)
}

/// Parses the JSON; a syntax error names its line (`.gltf`) or byte offset (`.glb`).
fn parse_json(cx: Cx<'_>, text: &[u8], glb_offset: Option<u64>) -> R<Value> {
    let bom = if text.starts_with(b"\xEF\xBB\xBF") { 3 } else { 0 };
    let text = &text[bom..];
    serde_json::from_slice(text).map_err(|e| {
        let full = e.to_string();
        let reason = full.rfind(" at line ").map_or(&full[..], |i| &full[..i]);
        let (line, column) = (e.line(), e.column());
        match glb_offset {
            _ if line == 0 => cx.located(Location::File, format!("invalid JSON: {reason}")),
            None => cx.located(Location::Line(line), format!("invalid JSON (column {column}): {reason}")),
            Some(start) => {
                let line_start = match line {
                    1 => 0,
                    _ => text.iter().enumerate().filter(|&(_, &b)| b == b'\n').nth(line - 2).map_or(0, |(i, _)| i + 1),
                };
                let at = start + (bom + line_start + column.saturating_sub(1)) as u64;
                cx.located(
                    Location::Byte(at),
                    format!("invalid JSON in the JSON chunk (line {line}, column {column}): {reason}"),
                )
            }
        }
    })
}

/// Refuses a file that is not glTF 2.x or that requires an extension Prism lacks.
fn check_asset(root: &Obj) -> R<()> {
    let cx = root.cx;
    let asset = root.opt_obj("asset")?.ok_or_else(|| cx.at("asset", "missing: a glTF file has an asset object"))?;
    if let Some(Value::Number(v)) = asset.map.get("version") {
        // glTF 1.0 files wrote it as a number.
        return Err(cx.at("asset.version", format!("unsupported glTF version {v}: Prism reads glTF 2.0")));
    }
    let version = asset.opt_str("version")?.ok_or_else(|| cx.at("asset.version", "missing (required)"))?;
    let major = |v: &str| v.split('.').next().and_then(|m| m.parse::<u32>().ok());
    if major(version) != Some(2) {
        return Err(cx.at("asset.version", format!("unsupported glTF version {version:?}: Prism reads glTF 2.0")));
    }
    if let Some(min) = asset.opt_str("minVersion")?
        && (major(min) != Some(2) || min.split('.').nth(1).is_some_and(|m| m != "0"))
    {
        return Err(cx.at("asset.minVersion", format!("the file needs glTF {min}: Prism reads glTF 2.0")));
    }
    extensions::check_required(root)
}

/// Things skipped safely, counted by kind.
#[derive(Default)]
pub(super) struct Warnings {
    counts: BTreeMap<String, usize>,
    /// Extensions ignored: how many uses were met, and what Prism does instead.
    extensions: BTreeMap<String, (usize, Option<&'static str>)>,
}

impl Warnings {
    /// Counts one more of `what`, a phrase that reads after a number, with `(s)` or
    /// `(es)` where the plural differs.
    pub fn add(&mut self, what: impl Into<String>) {
        *self.counts.entry(what.into()).or_default() += 1;
    }

    fn add_n(&mut self, what: &str, n: usize) {
        if n > 0 {
            *self.counts.entry(what.to_owned()).or_default() += n;
        }
    }

    /// One use of extension `name`, which Prism ignores: all of a name's
    /// uses and its listing in `extensionsUsed` make one warning.
    pub fn extension(&mut self, name: &str) {
        let e = self.extensions.entry(name.to_owned()).or_default();
        e.0 += 1;
        e.1 = e.1.or(extensions::instead(name));
    }

    /// An ignored extension the file lists in `extensionsUsed`, and what
    /// Prism does instead.
    fn extension_listed(&mut self, name: &str, instead: Option<&'static str>) {
        let e = self.extensions.entry(name.to_owned()).or_default();
        e.1 = e.1.or(instead);
    }

    fn finish(self) -> Vec<String> {
        let number = |what: &str, n: usize| match n {
            1 => what.replace("(s)", "").replace("(es)", ""),
            _ => what.replace("(s)", "s").replace("(es)", "es"),
        };
        let mut out: Vec<String> =
            self.counts.into_iter().map(|(what, n)| format!("{n} {}", number(&what, n))).collect();
        for (name, (uses, instead)) in self.extensions {
            let uses = match uses {
                0 => String::new(),
                n => format!(" ({})", super::counted(n, "use", "uses")),
            };
            let instead = instead.map_or_else(String::new, |w| format!(": {w}"));
            out.push(format!("extension {name} ignored{uses}{instead}"));
        }
        out
    }
}

struct Reader<'a> {
    tables: Tables<'a>,
    images: Images<'a>,
    meshes: &'a [Value],
    materials: &'a [Value],
    out: ImportedScene,
    /// Per glTF mesh, once read: the indices in `out.meshes` of its kept primitives.
    mesh_cache: Vec<Option<Vec<usize>>>,
    /// glTF material index → index in `out.materials`, filled on first use.
    material_map: BTreeMap<usize, usize>,
    /// Per material of `out.materials`: the uv sets other than the first
    /// its textures read, each with the JSON path of the `texCoord` asking.
    texcoords: Vec<Vec<(String, u64)>>,
    warn: Warnings,
    /// The JSON's length, which bounds the placements (see [`INSTANCES_PER_BYTE`]).
    json_bytes: usize,
}

impl<'a> Reader<'a> {
    fn read_scene(&mut self, root: &Obj<'a>) -> R<()> {
        let cx = self.tables.cx;
        let nodes = root.array("nodes")?;
        let parent = hierarchy(cx, nodes)?;
        let scenes = root.array("scenes")?;
        let chosen = match root.opt_index("scene", "scenes", scenes.len())? {
            Some(s) => Some(s),
            None if !scenes.is_empty() => Some(0),
            None => None,
        };
        let roots: Vec<usize> = match chosen {
            Some(s) => {
                let scene = element(cx, scenes, s, "scenes")?;
                let list = scene.indices("nodes", "nodes", nodes.len())?;
                let mut listed = vec![false; nodes.len()];
                for (k, &n) in list.iter().enumerate() {
                    let at = || scene.key_path(&format!("nodes[{k}]"));
                    if let Some(p) = parent[n] {
                        return Err(
                            cx.at(&at(), format!("nodes[{n}] is a child of nodes[{p}]: a scene lists root nodes"))
                        );
                    }
                    if std::mem::replace(&mut listed[n], true) {
                        return Err(cx.at(&at(), format!("nodes[{n}] is listed twice")));
                    }
                }
                list
            }
            None => (0..nodes.len()).filter(|&n| parent[n].is_none()).collect(),
        };
        self.warn.add_n("animation(s) ignored", root.array("animations")?.len());

        const IDENTITY: [f64; 16] = [1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.];
        // Depth-first, parents before children, in file order. `hierarchy` proved the
        // nodes a forest and the roots are distinct, so this visits each node at most
        // once and terminates.
        let mut stack: Vec<(usize, [f64; 16])> = roots.into_iter().rev().map(|n| (n, IDENTITY)).collect();
        let mut cameras = camera::Cameras::new(cx, root.array("cameras")?);
        let mut lights = lights::Lights::new(root)?;
        // (glTF mesh, world matrix, node name, node path) for each node with a mesh, in visit order.
        let mut placements = Vec::new();
        while let Some((n, parent_world)) = stack.pop() {
            let node = element(cx, nodes, n, "nodes")?;
            let world = mul(&parent_world, &local_matrix(&node)?);
            let matrix = world.map(|x| x as f32);
            if matrix.iter().any(|x| !x.is_finite()) {
                return Err(cx.at(&node.path, "the composed transform overflows f32"));
            }
            let name = node.opt_str("name")?.map_or_else(|| format!("node{n}"), str::to_owned);
            cameras.place(&node, &name, matrix)?;
            lights.place(&node, &name, matrix)?;
            if let Some(m) = node.opt_index("mesh", "meshes", self.meshes.len())? {
                placements.push((m, matrix, name, node.path.clone()));
            }
            if node.has("skin") {
                self.warn.add("skin(s) ignored (meshes drawn unskinned)");
            }
            let children = node.indices("children", "nodes", nodes.len())?;
            stack.extend(children.into_iter().rev().map(|c| (c, world)));
        }
        // Placed meshes are read in file order, so `out.meshes` follows the file.
        let mut used = vec![false; self.meshes.len()];
        for &(m, ..) in &placements {
            used[m] = true;
        }
        for m in (0..self.meshes.len()).filter(|&m| used[m]) {
            self.mesh(m)?;
        }
        // Counted before any is made: a mesh of many primitives at many nodes
        // is refused at the node that crosses the limit, with nothing allocated.
        let max = self.json_bytes.saturating_mul(INSTANCES_PER_BYTE).saturating_add(INSTANCES_FREE).min(MAX_INSTANCES);
        let mut total = 0usize;
        for (m, _, _, at) in &placements {
            total += self.mesh_cache[*m].as_ref().map_or(0, Vec::len);
            if total > max {
                return Err(cx.at(
                    at,
                    format!(
                        "more than {max} instances (node × triangle primitive): an absurd count for a document of \
                         {} JSON bytes (at most {INSTANCES_PER_BYTE} per byte plus {INSTANCES_FREE}, and \
                         {MAX_INSTANCES} in all)",
                        self.json_bytes
                    ),
                ));
            }
        }
        self.out.instances.reserve_exact(total);
        for (m, matrix, name, _) in placements {
            for mesh in self.mesh(m)? {
                self.out.instances.push(Instance { mesh, matrix, name: name.clone() });
            }
        }
        self.out.cameras = cameras.finish(&mut self.warn);
        self.out.lights = lights.finish(&mut self.warn);
        let unplaced = used.iter().filter(|&&u| !u).count();
        self.warn.add_n("mesh(es) not placed by the scene skipped", unplaced);
        Ok(())
    }

    /// The `out.meshes` indices of glTF mesh `m`'s triangle primitives, read once.
    fn mesh(&mut self, m: usize) -> R<Vec<usize>> {
        if let Some(done) = &self.mesh_cache[m] {
            return Ok(done.clone());
        }
        let cx = self.tables.cx;
        let mesh = element(cx, self.meshes, m, "meshes")?;
        let prims = mesh.array("primitives")?;
        if prims.is_empty() {
            return Err(cx.at(&mesh.key_path("primitives"), "a mesh needs at least one primitive"));
        }
        let base = mesh.opt_str("name")?.map_or_else(|| format!("mesh{m}"), str::to_owned);
        let mut kept = Vec::new();
        for p in 0..prims.len() {
            let prim = element(cx, prims, p, &mesh.key_path("primitives"))?;
            let name = if prims.len() == 1 { base.clone() } else { format!("{base}[{p}]") };
            if let Some(data) = self.primitive(&prim, name)? {
                kept.push(self.out.meshes.len());
                self.out.meshes.push(data);
            }
        }
        self.mesh_cache[m] = Some(kept.clone());
        Ok(kept)
    }

    /// One primitive as a triangle mesh, or `None` when it is skipped.
    fn primitive(&mut self, prim: &Obj<'a>, name: String) -> R<Option<MeshData>> {
        let cx = self.tables.cx;
        let mode = prim.opt_uint("mode")?.unwrap_or(4);
        match mode {
            0..=3 => {
                self.warn.add("primitive(s) of points or lines skipped");
                return Ok(None);
            }
            4..=6 => {}
            _ => return Err(cx.at(&prim.key_path("mode"), format!("{mode} is not a glTF primitive mode (0 to 6)"))),
        }
        let attrs =
            prim.opt_obj("attributes")?.ok_or_else(|| cx.at(&prim.key_path("attributes"), "missing (required)"))?;
        let unused = attrs.map.keys().filter(|k| !attributes::READ.contains(&k.as_str()));
        self.warn.add_n(
            "vertex attribute(s) other than POSITION, NORMAL, TEXCOORD_0, TEXCOORD_1, COLOR_0 and TANGENT ignored",
            unused.count(),
        );
        if prim.has("targets") {
            self.warn.add("primitive(s) with morph targets: targets ignored");
        }
        let compressed = match prim.opt_obj("extensions")? {
            Some(e) => e.opt_obj("KHR_draco_mesh_compression")?,
            None => None,
        };
        let geometry = match compressed {
            Some(d) => draco::decode(&self.tables, prim, &attrs, &d, mode)?,
            None => primitive::read(&self.tables, prim, &attrs, mode)?,
        };
        let Geometry { positions, normals, uvs, uvs1, tangents, attributes, triangles } = geometry;
        if triangles.is_empty() {
            self.warn.add("primitive(s) without a triangle skipped");
            return Ok(None);
        }
        let material = match prim.opt_index("material", "materials", self.materials.len())? {
            Some(g) => Some(self.material(g)?),
            None => None,
        };
        if let Some(i) = material {
            self.check_texcoords(i, &attrs)?;
        }
        let mut mesh = MeshData { name, positions, normals, uvs, uvs1, tangents, triangles, material, attributes };
        let normal_mapped = material.is_some_and(|i| {
            self.out.materials[i].pbr.as_ref().is_some_and(|p| {
                p.normal_texture.is_some() || p.layers.clearcoat.as_ref().is_some_and(|c| c.normal_texture.is_some())
            })
        });
        if normal_mapped && mesh.tangents.is_none() && !tangents::generate(&mut mesh) {
            self.warn.add(
                "normal-mapped primitive(s) without TANGENT, NORMAL or TEXCOORD_0: tangents follow the uvs of each triangle",
            );
        }
        Ok(Some(mesh))
    }

    /// Refuses a primitive that lacks a uv set its material's textures read
    /// (glTF 3.9.2: the primitive MUST have it); a set past the two Prism
    /// reads, where the primitive has it, is warned of and read as the first.
    fn check_texcoords(&mut self, material: usize, attrs: &Obj) -> R<()> {
        for (at, set) in &self.texcoords[material] {
            let key = format!("TEXCOORD_{set}");
            if !attrs.has(&key) {
                return Err(self.tables.cx.at(
                    at,
                    format!("{set} names {key}, which the primitive at {} that uses the material lacks", attrs.path),
                ));
            }
            if *set > 1 {
                self.warn.add("texture(s) on TEXCOORD_2 or later read with TEXCOORD_0");
            }
        }
        Ok(())
    }

    fn material(&mut self, g: usize) -> R<usize> {
        if let Some(&i) = self.material_map.get(&g) {
            return Ok(i);
        }
        let (m, texcoords) = material::material(&self.tables, &self.images, self.materials, g, &mut self.warn)?;
        let i = self.out.materials.len();
        self.out.materials.push(m);
        self.texcoords.push(texcoords);
        self.material_map.insert(g, i);
        Ok(i)
    }
}

/// Checks that the node hierarchy is a forest (one parent per node, no cycles)
/// and returns each node's parent.
fn hierarchy(cx: Cx<'_>, nodes: &[Value]) -> R<Vec<Option<usize>>> {
    let mut parent: Vec<Option<usize>> = vec![None; nodes.len()];
    for i in 0..nodes.len() {
        let node = element(cx, nodes, i, "nodes")?;
        for (k, c) in node.indices("children", "nodes", nodes.len())?.into_iter().enumerate() {
            let at = node.key_path(&format!("children[{k}]"));
            if c == i {
                return Err(cx.at(&at, format!("nodes[{i}] is its own child: the node hierarchy has a cycle")));
            }
            if let Some(p) = parent[c] {
                return Err(cx.at(&at, format!("nodes[{c}] is already a child of nodes[{p}]: a node has one parent")));
            }
            parent[c] = Some(i);
        }
    }
    // Each node has at most one parent, so following parents either ends at a root or loops.
    const UNSEEN: u8 = 0;
    const ON_PATH: u8 = 1;
    const ROOTED: u8 = 2;
    let mut state = vec![UNSEEN; nodes.len()];
    for start in 0..nodes.len() {
        let mut path = Vec::new();
        let mut cur = Some(start);
        while let Some(c) = cur {
            match state[c] {
                ROOTED => break,
                ON_PATH => {
                    let from = path.iter().position(|&x| x == c).unwrap_or(0);
                    let mut cycle: Vec<String> = path[from..].iter().rev().map(|x| format!("nodes[{x}]")).collect();
                    cycle.push(format!("nodes[{}]", path[path.len() - 1]));
                    let p = parent[c].unwrap_or(c);
                    return Err(cx.at(
                        &format!("nodes[{p}].children"),
                        format!("the node hierarchy has a cycle: {}", cycle.join(" → ")),
                    ));
                }
                _ => {}
            }
            state[c] = ON_PATH;
            path.push(c);
            cur = parent[c];
        }
        for x in path {
            state[x] = ROOTED;
        }
    }
    Ok(parent)
}

/// A node's local matrix, column-major: its `matrix`, or `T·R·S`.
fn local_matrix(node: &Obj) -> R<[f64; 16]> {
    let cx = node.cx;
    let t = node.opt_floats::<3>("translation")?;
    let r = node.opt_floats::<4>("rotation")?;
    let s = node.opt_floats::<3>("scale")?;
    if let Some(m) = node.opt_floats::<16>("matrix")? {
        if t.is_some() || r.is_some() || s.is_some() {
            return Err(
                cx.at(&node.path, "has both matrix and translation/rotation/scale: glTF allows one or the other")
            );
        }
        let row = [m[3], m[7], m[11], m[15]];
        if row.iter().zip([0.0, 0.0, 0.0, 1.0]).any(|(a, b)| (a - b).abs() > 1e-6) {
            return Err(cx.at(
                &node.key_path("matrix"),
                format!("not an affine transform: its last row (elements 3, 7, 11, 15) is {row:?}, not [0, 0, 0, 1]"),
            ));
        }
        let mut m = m;
        (m[3], m[7], m[11], m[15]) = (0.0, 0.0, 0.0, 1.0);
        return Ok(m);
    }
    let [tx, ty, tz] = t.unwrap_or([0.0; 3]);
    let [sx, sy, sz] = s.unwrap_or([1.0; 3]);
    let [x, y, z, w] = r.unwrap_or([0.0, 0.0, 0.0, 1.0]);
    let len = (x * x + y * y + z * z + w * w).sqrt();
    if len < 1e-6 {
        return Err(cx.at(&node.key_path("rotation"), "a zero quaternion is not a rotation"));
    }
    // Exporters round unit quaternions; normalising keeps R orthonormal.
    let (x, y, z, w) = (x / len, y / len, z / len, w / len);
    let rot = [
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
        [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
        [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
    ];
    let scale = [sx, sy, sz];
    let mut m = [0.0; 16];
    for c in 0..3 {
        for r in 0..3 {
            m[c * 4 + r] = rot[r][c] * scale[c];
        }
    }
    (m[12], m[13], m[14], m[15]) = (tx, ty, tz, 1.0);
    Ok(m)
}

/// `a·b` for column-major 4×4 matrices.
fn mul(a: &[f64; 16], b: &[f64; 16]) -> [f64; 16] {
    let mut out = [0.0; 16];
    for c in 0..4 {
        for r in 0..4 {
            out[c * 4 + r] = (0..4).map(|k| a[k * 4 + r] * b[c * 4 + k]).sum();
        }
    }
    out
}

/// All elements of a float attribute, refusing NaN and infinities.
fn finite<const N: usize>(t: &Tables<'_>, acc: &Accessor, at: &str) -> R<Vec<[f32; N]>> {
    let cx = t.cx;
    t.charge(acc, at)?;
    let mut out = Vec::with_capacity(acc.count);
    for k in 0..acc.count {
        let v: [f32; N] = acc.floats(k);
        if v.iter().any(|x| !x.is_finite()) {
            return Err(cx.at(at, format!("element {k} of accessors[{}] is not finite: {v:?}", acc.index)));
        }
        out.push(v);
    }
    Ok(out)
}

/// Refuses a vertex attribute whose count differs from POSITION's.
fn same_count<'b>(cx: Cx<'_>, acc: Accessor<'b>, pos: &Accessor, at: &str) -> R<Accessor<'b>> {
    if acc.count != pos.count {
        return Err(cx.at(
            at,
            format!(
                "accessors[{}] has {} elements but POSITION (accessors[{}]) has {}",
                acc.index, acc.count, pos.index, pos.count
            ),
        ));
    }
    Ok(acc)
}
