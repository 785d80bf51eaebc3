//! `render::object_rect` holds every pixel of its object, so a region render of it
//! sees exactly the object's pixels of the full frame (what the expert's views and
//! the hotspot's pixel shares rely on).

use hearth_env::render::{object_rect, render, render_region, Camera};
use hearth_env::{Action, ActionKind, ObjectId, Sim};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn object_rects_hold_every_pixel_of_their_object() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut checked = 0usize;
    for fp in [1, 14, 203, 317, 402] {
        let mut sim = Sim::new(fp, 3).expect("floorplan");
        for _ in 0..12 {
            let kind = ActionKind::from_id(rng.random_range(1..9u8)).expect("motion id");
            sim.step(Action::at(kind, 0.5, 0.5));
            let w = sim.world();
            let cam = Camera::egocentric(&w.agent, 300, 300);
            let full = render(w, &cam);
            for o in w.objects.iter().filter(|o| o.alive) {
                let id: ObjectId = o.id;
                let (x0, y0, x1, y1) = object_rect(w, &cam, id);
                let r = render_region(w, &cam, x0, y0, x1, y1);
                let mut inside = 0;
                for (i, v) in full.instance.iter().enumerate() {
                    if *v != id.instance() {
                        continue;
                    }
                    let (x, y) = (i % 300, i / 300);
                    assert!(
                        (x0..x1).contains(&x) && (y0..y1).contains(&y),
                        "floorplan {fp}: pixel ({x}, {y}) of {id:?} outside {:?}",
                        (x0, y0, x1, y1)
                    );
                    let j = (y - y0) * r.width + (x - x0);
                    assert_eq!(r.instance[j], *v);
                    assert_eq!(r.depth[j].to_bits(), full.depth[i].to_bits());
                    inside += 1;
                }
                let count = r.instance.iter().filter(|v| **v == id.instance()).count();
                assert_eq!(count, inside, "floorplan {fp}: {id:?}");
                checked += inside;
            }
        }
    }
    assert!(checked > 100_000, "only {checked} object pixels checked");
}
