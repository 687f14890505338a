//! How long a parameter edit and a render of it take beside a cold load and
//! render: `cargo run --release -p prism-scene --example edit_timing --
//! SCENE [WIDTH HEIGHT] [MATERIAL_PARAM] [OBJECT]`. It renders at 1 spp,
//! loads the scene once, sets the colour `MATERIAL_PARAM` (default: the
//! first colour parameter) and moves `OBJECT` (default: the first object),
//! and prints each step's wall time. A measurement, not a test.

use prism_scene::{Overrides, ParamKind, ParamValue};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().ok_or("usage: edit_timing SCENE [WIDTH HEIGHT] [MATERIAL_PARAM] [OBJECT]")?;
    let size = |i: usize| args.get(i).map(|s| s.parse::<u32>()).transpose();
    let overrides = Overrides { width: size(1)?, height: size(2)?, spp: Some(1), ..Default::default() };
    let threads = prism::Threads::new(0)?;
    let t = Instant::now();
    let mut l = prism_scene::load_file(std::path::Path::new(path), &overrides)?;
    let load = t.elapsed();
    let t = Instant::now();
    let (first, _) = prism::render(&l.scene, &l.settings, &threads)?;
    let render = t.elapsed();
    let list = l.params.list();
    let colour = match args.get(3) {
        Some(n) => n.clone(),
        None => list
            .iter()
            .find(|p| p.kind == ParamKind::Color && p.name.starts_with("materials."))
            .ok_or("no colour")?
            .name
            .clone(),
    };
    let object = match args.get(4) {
        Some(n) => format!("objects.{n}.transform"),
        None => list.iter().find(|p| p.kind == ParamKind::Matrix).ok_or("no object")?.name.clone(),
    };
    let t = Instant::now();
    l.params.set(&colour, ParamValue::Vec3(prism::Vec3::new(0.9, 0.3, 0.2)))?;
    l.params.apply(&mut l.scene)?;
    let material_apply = t.elapsed();
    let t = Instant::now();
    let (second, _) = prism::render(&l.scene, &l.settings, &threads)?;
    let material_render = t.elapsed();
    let ParamValue::Matrix(mut m) = l.params.get(&object)?.value else { return Err("not a matrix".into()) };
    m[0][3] += 0.01;
    let t = Instant::now();
    l.params.set(&object, ParamValue::Matrix(m))?;
    l.params.apply(&mut l.scene)?;
    let transform_apply = t.elapsed();
    let t = Instant::now();
    let (third, _) = prism::render(&l.scene, &l.settings, &threads)?;
    let transform_render = t.elapsed();
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    let cold = ms(load) + ms(render);
    println!("scene {path}, {}x{} at 1 spp, {} threads", l.settings.width, l.settings.height, threads.count());
    println!("cold load {:.1} ms + render {:.1} ms = {cold:.1} ms", ms(load), ms(render));
    let row = |what: &str, apply, render| {
        let total = ms(apply) + ms(render);
        println!(
            "{what}: apply {:.2} ms + render {:.1} ms = {total:.1} ms ({:.1} % of cold)",
            ms(apply),
            ms(render),
            100.0 * total / cold
        );
    };
    row(&format!("edit {colour}"), material_apply, material_render);
    row(&format!("edit {object}"), transform_apply, transform_render);
    let changed = |a: &prism::Image, b: &prism::Image| a.pixels.iter().zip(&b.pixels).filter(|(x, y)| x != y).count();
    println!("pixels changed: by the colour {}, by the move {}", changed(&first, &second), changed(&second, &third));
    Ok(())
}
