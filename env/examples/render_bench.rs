//! Renderer throughput on one core: median frames per second at 300 x 300 and
//! 128 x 128 for a hand-built 5 m x 5 m kitchen of about 200 objects, over a
//! ring of agent poses, plus the cost of a 7 x 7 `render_region` window.
//!
//! Run with `cargo run --release -p hearth-env --example render_bench`.

use hearth_env::catalog::ObjectType as T;
use hearth_env::geom::Vec3;
use hearth_env::render::{render, render_region, Camera};
use hearth_env::scene::RoomType;
use hearth_env::world::{Agent, Room, World};
use std::time::Instant;

fn room() -> World {
    let mut w = World {
        floorplan: 0,
        seed: 0,
        room: Room {
            kind: RoomType::Kitchen,
            width: 5.0,
            depth: 5.0,
            height: 2.6,
        },
        objects: vec![],
        agent: Agent {
            gx: 10,
            gz: 10,
            heading: 0,
            pitch: 0,
            held: None,
        },
    };
    let v = Vec3::new;
    w.add(T::Floor, v(2.5, -0.01, 2.5), 0, v(5.0, 0.01, 5.0), None);
    w.add(T::Wall, v(2.5, 0.0, -0.05), 0, v(5.0, 2.6, 0.1), None);
    w.add(T::Wall, v(2.5, 0.0, 5.05), 2, v(5.0, 2.6, 0.1), None);
    w.add(T::Wall, v(-0.05, 0.0, 2.5), 3, v(0.1, 2.6, 5.0), None);
    w.add(T::Wall, v(5.05, 0.0, 2.5), 1, v(0.1, 2.6, 5.0), None);
    let mut tops = Vec::new();
    // Counters along two walls, cabinets above them, drawers in them.
    for i in 0..5 {
        let x = 0.5 + i as f32;
        tops.push(w.add(T::CounterTop, v(x, 0.0, 4.7), 0, v(1.0, 0.9, 0.6), None));
        w.add(T::Cabinet, v(x, 1.5, 4.72), 0, v(0.9, 0.7, 0.55), None);
        w.add(T::Drawer, v(x, 0.65, 4.65), 0, v(0.5, 0.18, 0.5), None);
        let z = 0.5 + i as f32;
        tops.push(w.add(T::CounterTop, v(4.7, 0.0, z), 1, v(0.6, 0.9, 1.0), None));
        w.add(T::Drawer, v(4.65, 0.65, z), 1, v(0.5, 0.18, 0.5), None);
    }
    w.add(T::Fridge, v(0.4, 0.0, 0.5), 3, v(0.75, 1.8, 0.8), None);
    tops.push(w.add(T::DiningTable, v(2.0, 0.0, 2.5), 0, v(1.4, 0.76, 0.9), None));
    for (x, z) in [(1.5, 1.8), (2.5, 1.8), (1.5, 3.2), (2.5, 3.2)] {
        w.add(T::Chair, v(x, 0.0, z), 0, v(0.45, 0.9, 0.45), None);
    }
    w.add(T::GarbageCan, v(0.3, 0.0, 2.0), 0, v(0.35, 0.5, 0.35), None);
    w.add(T::Window, v(2.5, 1.2, 4.98), 0, v(1.2, 1.0, 0.04), None);
    let small = [
        T::Apple,
        T::Mug,
        T::Cup,
        T::Bowl,
        T::Plate,
        T::Bread,
        T::Tomato,
        T::Knife,
        T::Pot,
        T::Egg,
    ];
    let mut n = 0;
    while w.objects.len() < 200 {
        let top = tops[n % tops.len()];
        let b = w.obj(top).aabb();
        let k = small[n % small.len()];
        let s = k.info().size;
        let fx = ((n * 7919) % 97) as f32 / 97.0;
        let fz = ((n * 104_729) % 89) as f32 / 89.0;
        let x = b.min.x + 0.1 + fx * (b.max.x - b.min.x - 0.2);
        let z = b.min.z + 0.1 + fz * (b.max.z - b.min.z - 0.2);
        w.add(k, v(x, b.max.y, z), 0, v(s[0], s[1], s[2]), Some(top));
        n += 1;
    }
    w
}

/// Nanoseconds this thread has spent on a CPU (Linux schedstat), so the numbers
/// hold on a loaded machine; falls back to wall-clock time elsewhere.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// (frames/s by CPU time, frames/s by wall-clock time), medians over 7 batches.
fn median_fps(w: &World, res: usize, frames: usize) -> (f64, f64) {
    let poses: Vec<Camera> = (0..8)
        .map(|i| {
            let a = Agent {
                gx: 6 + i % 3 * 4,
                gz: 6 + i / 3 * 3,
                heading: (i as u16 * 90) % 360,
                pitch: [0i16, 30, -30, 60][i as usize % 4],
                held: None,
            };
            Camera::egocentric(&a, res, res)
        })
        .collect();
    let (mut rates, mut walls) = (Vec::new(), Vec::new());
    for _ in 0..7 {
        let t = Instant::now();
        let c0 = cpu_ns();
        let mut sum = 0u64;
        for f in 0..frames {
            sum += render(w, &poses[f % poses.len()]).instance[res * res / 2] as u64;
        }
        std::hint::black_box(sum);
        let wall = t.elapsed().as_secs_f64();
        let cpu = match (c0, cpu_ns()) {
            (Some(a), Some(b)) => (b - a) as f64 * 1e-9,
            _ => wall,
        };
        rates.push(frames as f64 / cpu);
        walls.push(frames as f64 / wall);
    }
    rates.sort_by(|a, b| a.total_cmp(b));
    walls.sort_by(|a, b| a.total_cmp(b));
    (rates[rates.len() / 2], walls[walls.len() / 2])
}

fn main() {
    let w = room();
    println!("objects: {}", w.objects.len());
    for (res, n) in [(300, 400), (128, 1500)] {
        let (cpu, wall) = median_fps(&w, res, n);
        println!("{res}x{res}: {cpu:.0} frames/s per core (CPU time), {wall:.0} by wall clock");
    }
    let cam = Camera::egocentric(&w.agent, 300, 300);
    let n = 20_000;
    let t = Instant::now();
    let mut s = 0u64;
    for i in 0..n {
        let x = (i * 37) % 290;
        s += render_region(&w, &cam, x, 146, x + 7, 153).instance[24] as u64;
    }
    std::hint::black_box(s);
    println!(
        "render_region 7x7: {:.2} us",
        t.elapsed().as_secs_f64() * 1e6 / n as f64
    );
}
