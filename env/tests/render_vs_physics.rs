//! The renderer and the physics mirror agree: in generated homes, the depth of a
//! pixel is the planar distance of the physics ray cast through it, and the
//! instance id is the object that ray hits, wherever the hit object is drawn as
//! the box the physics mirrors (walls, floors, box-shaped furniture).

use hearth_env::catalog::Shape;
use hearth_env::{Action, ActionKind, ObjectId, Sim};

#[test]
fn depth_and_instance_match_ray_casts() {
    let (mut checked, mut agree) = (0usize, 0usize);
    for fp in [1, 7, 204, 222, 303, 318, 405, 430] {
        let mut sim = Sim::new(fp, 5).unwrap();
        for turn in 0..4 {
            let res = 60;
            let cam = sim.camera(res, res);
            let frame = sim.render(res, res).unwrap();
            let (fwd, _, _) = cam.basis();
            for py in (0..res).step_by(3) {
                for px in (0..res).step_by(3) {
                    let i = py * res + px;
                    let Some(id) = ObjectId::from_instance(frame.instance[i]) else {
                        continue;
                    };
                    let o = sim.world().obj(id);
                    if !matches!(o.kind.info().shape, Shape::Box | Shape::Slab) {
                        continue;
                    }
                    let (origin, dir) = cam.ray(
                        (px as f32 + 0.5) / res as f32,
                        (py as f32 + 0.5) / res as f32,
                    );
                    let Some(hit) = sim.physics().cast_ray(origin, dir, 50.0) else {
                        continue;
                    };
                    checked += 1;
                    let planar = hit.distance * dir.dot(fwd);
                    if hit.object == id && (planar - frame.depth[i]).abs() < 0.01 {
                        agree += 1;
                    }
                }
            }
            if turn == 0 {
                // The centre pixel, exactly.
                let c = (res / 2) * res + res / 2;
                let (origin, dir) = cam.ray(0.5 + 0.5 / res as f32, 0.5 + 0.5 / res as f32);
                if let (Some(hit), Some(id)) = (
                    sim.physics().cast_ray(origin, dir, 50.0),
                    ObjectId::from_instance(frame.instance[c]),
                ) {
                    if matches!(
                        sim.world().obj(id).kind.info().shape,
                        Shape::Box | Shape::Slab
                    ) {
                        assert_eq!(hit.object, id, "floorplan {fp}: centre ray");
                        assert!(
                            (hit.distance * dir.dot(fwd) - frame.depth[c]).abs() < 0.01,
                            "floorplan {fp}"
                        );
                    }
                }
            }
            sim.step(Action::motion(ActionKind::TurnRight));
        }
    }
    eprintln!("{agree} of {checked} pixels agree");
    assert!(checked > 2000, "only {checked} pixels checked");
    // Edges and thin parts (door handles, proud drawer fronts) are drawn but not mirrored.
    assert!(
        agree * 100 >= checked * 95,
        "{agree} of {checked} pixels agree"
    );
}
