//! Success of the previous action from the pixel change between two frames (FILM's
//! `_get_approximate_success`, HELPER's `CheckSuccessfulAction`): label the
//! 8-connected regions of changed pixels and compare the largest with a threshold
//! (500 px for Open/Close, 100 px otherwise, at 300 x 300; scaled with the frame area).

use hearth_env::ActionKind;

/// A pixel counts as changed when some channel differs by more than this.
const CHANNEL_TOL: u8 = 8;

/// Size in pixels of the largest 8-connected region where `a` and `b` (RGB, 3 bytes
/// per pixel, `w` x `h`) differ.
pub fn largest_changed_region(a: &[u8], b: &[u8], w: usize, h: usize) -> usize {
    if a.len() != b.len() || a.len() != w * h * 3 {
        return 0;
    }
    let mut changed: Vec<bool> = (0..w * h)
        .map(|i| (0..3).any(|c| a[3 * i + c].abs_diff(b[3 * i + c]) > CHANNEL_TOL))
        .collect();
    let mut best = 0;
    let mut stack = Vec::new();
    for s in 0..w * h {
        if !changed[s] {
            continue;
        }
        changed[s] = false;
        stack.push(s);
        let mut n = 0;
        while let Some(i) = stack.pop() {
            n += 1;
            let (x, y) = ((i % w) as i64, (i / w) as i64);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                        continue;
                    }
                    let j = ny as usize * w + nx as usize;
                    if changed[j] {
                        changed[j] = false;
                        stack.push(j);
                    }
                }
            }
        }
        best = best.max(n);
    }
    best
}

/// Whether two frames differ at all. The renderer is deterministic, so a motion that
/// failed leaves the frame byte-identical, while a successful one (a strafe along a
/// plain wall included) changes at least a few pixels: for motions this is the
/// success test (FILM's 100 px region misses strafes along uniform walls).
pub fn any_change(a: &[u8], b: &[u8]) -> bool {
    a.len() == b.len() && a != b
}

/// The region size above which action `kind` counts as successful at `w` x `h`.
pub fn threshold(kind: ActionKind, w: usize, h: usize) -> usize {
    let base = match kind {
        ActionKind::Open | ActionKind::Close => 500.0,
        _ => 100.0,
    };
    (base * (w * h) as f32 / (300.0 * 300.0)).round() as usize
}

/// Whether the change from `before` to `after` shows that `kind` succeeded.
pub fn succeeded(kind: ActionKind, before: &[u8], after: &[u8], w: usize, h: usize) -> bool {
    largest_changed_region(before, after, w, h) > threshold(kind, w, h)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(w: usize, h: usize, rect: Option<(usize, usize, usize, usize)>) -> Vec<u8> {
        let mut f = vec![100u8; w * h * 3];
        if let Some((x0, y0, x1, y1)) = rect {
            for y in y0..y1 {
                for x in x0..x1 {
                    f[3 * (y * w + x)] = 200;
                }
            }
        }
        f
    }

    #[test]
    fn largest_region_counts_8_connected_changes() {
        let a = frame(300, 300, None);
        let b = frame(300, 300, Some((10, 10, 30, 30)));
        assert_eq!(largest_changed_region(&a, &b, 300, 300), 400);
        assert!(succeeded(ActionKind::Pickup, &a, &b, 300, 300));
        assert!(!succeeded(ActionKind::Open, &a, &b, 300, 300));
        // Two diagonal pixels are one region.
        let mut c = a.clone();
        c[3 * (5 * 300 + 5)] = 0;
        c[3 * (6 * 300 + 6)] = 0;
        assert_eq!(largest_changed_region(&a, &c, 300, 300), 2);
        assert_eq!(largest_changed_region(&a, &a, 300, 300), 0);
        // Small noise is not a change.
        let mut d = a.clone();
        d[0] = 105;
        assert_eq!(largest_changed_region(&a, &d, 300, 300), 0);
        assert!(any_change(&a, &d));
        assert!(!any_change(&a, &a));
    }

    #[test]
    fn thresholds_scale_with_the_frame() {
        assert_eq!(threshold(ActionKind::Open, 300, 300), 500);
        assert_eq!(threshold(ActionKind::Forward, 300, 300), 100);
        assert_eq!(threshold(ActionKind::Close, 150, 150), 125);
    }
}
