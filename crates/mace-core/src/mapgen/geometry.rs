//! Exact integer tests on segments between cell coordinates (touching, distance at least
//! `c`), used to keep added tunnel links clear of the existing network. No floating point:
//! squared lengths and cross products in `i64`, their squares in `i128`.
//! It holds only what the tunnel generator needs, not a general geometry library.

use crate::grid::Cell;

/// Sign of the cross product `(b - a) × (c - a)`.
fn orient(a: Cell, b: Cell, c: Cell) -> i64 {
    let v =
        i64::from(b.x - a.x) * i64::from(c.y - a.y) - i64::from(b.y - a.y) * i64::from(c.x - a.x);
    v.signum()
}

/// Whether `c` lies on the segment `a`–`b`, given that the three are collinear.
fn on_segment(a: Cell, b: Cell, c: Cell) -> bool {
    c.x >= a.x.min(b.x) && c.x <= a.x.max(b.x) && c.y >= a.y.min(b.y) && c.y <= a.y.max(b.y)
}

/// Whether the closed segments `a`–`b` and `p`–`q` share a point.
pub(crate) fn segments_touch(a: Cell, b: Cell, p: Cell, q: Cell) -> bool {
    let (o1, o2, o3, o4) = (orient(a, b, p), orient(a, b, q), orient(p, q, a), orient(p, q, b));
    (o1 * o2 < 0 && o3 * o4 < 0)
        || (o1 == 0 && on_segment(a, b, p))
        || (o2 == 0 && on_segment(a, b, q))
        || (o3 == 0 && on_segment(p, q, a))
        || (o4 == 0 && on_segment(p, q, b))
}

/// Whether point `p` is at least `c` from the closed segment `a`–`b` (exact).
pub(crate) fn point_segment_at_least(p: Cell, a: Cell, b: Cell, c: i64) -> bool {
    let (abx, aby) = (i64::from(b.x - a.x), i64::from(b.y - a.y));
    let (apx, apy) = (i64::from(p.x - a.x), i64::from(p.y - a.y));
    let len2 = abx * abx + aby * aby;
    let t = apx * abx + apy * aby;
    if len2 == 0 || t <= 0 {
        return p.dist2_cells(a) >= c * c;
    }
    if t >= len2 {
        return p.dist2_cells(b) >= c * c;
    }
    // Distance² = cross² / len², compared without division.
    let cross = i128::from(abx * apy - aby * apx);
    cross * cross >= i128::from(c * c) * i128::from(len2)
}

/// Whether two non-crossing segments are at least `c` apart (the minimum is at an end).
pub(crate) fn segments_at_least(a: Cell, b: Cell, p: Cell, q: Cell, c: i64) -> bool {
    point_segment_at_least(a, p, q, c)
        && point_segment_at_least(b, p, q, c)
        && point_segment_at_least(p, a, b, c)
        && point_segment_at_least(q, a, b, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_geometry_is_exact() {
        let c = Cell::new;
        assert!(segments_touch(c(0, 0), c(4, 4), c(0, 4), c(4, 0)));
        assert!(segments_touch(c(0, 0), c(4, 0), c(4, 0), c(4, 3)), "shared end");
        assert!(!segments_touch(c(0, 0), c(4, 0), c(5, 0), c(9, 0)), "collinear, apart");
        assert!(segments_touch(c(0, 0), c(4, 0), c(3, 0), c(9, 0)), "collinear overlap");
        assert!(point_segment_at_least(c(2, 3), c(0, 0), c(4, 0), 3));
        assert!(!point_segment_at_least(c(2, 3), c(0, 0), c(4, 0), 4));
        assert!(point_segment_at_least(c(7, 4), c(0, 0), c(4, 0), 5), "beyond the end: 3-4-5");
        assert!(!point_segment_at_least(c(7, 4), c(0, 0), c(4, 0), 6));
    }
}
