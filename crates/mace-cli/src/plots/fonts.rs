//! The one font every plot uses: Ubuntu Light, embedded in the binary (from
//! `epaint_default_fonts`) and registered with plotters' `ab_glyph` renderer under the family
//! name `sans-serif`, so PNG text renders on a machine without any system font package.
//!
//! Why `sans-serif` and not a name of our own: the SVG backend writes the family name into
//! `font-family`, and every SVG viewer has a `sans-serif`, while a private name would fall
//! back to a serif face. The PNG side never consults the system, only plotters' own table.
//!
//! **Glyph spacing fix.** plotters 0.3.7 draws each glyph's ink box at the pen position and
//! drops the glyph's left side bearing, so letters with a wide bearing (`1`, `i`, `n`) sit
//! too far left and "0.010" reads as "0.01 0". plotters does add the font's `kern` pairs
//! between glyphs, so before registering we add a `kern` table (the font has none; its own
//! kerning lives in GPOS, which plotters ignores) whose pair `(a, b)` is
//! `xMin(b) − xMin(a)`. Summed along a string, the pairs before glyph `i` add
//! `xMin(i) − xMin(0)`: every glyph lands where its bearing puts it, the whole string moved
//! by the first glyph's bearing (about a pixel). The table covers printable Latin-1; other
//! characters render with the old spacing. If the patch fails the original font is used.

use plotters::style::{FontFamily, FontStyle, register_font};
use std::sync::OnceLock;

/// The family name to pass to every text style.
pub const FAMILY: &str = "sans-serif";

/// The family as plotters wants it.
pub fn family() -> FontFamily<'static> {
    FontFamily::Name(FAMILY)
}

/// The embedded font as registered: with the bearing `kern` table, or unchanged if adding
/// it failed.
fn font_bytes() -> &'static [u8] {
    static PATCHED: OnceLock<Vec<u8>> = OnceLock::new();
    PATCHED
        .get_or_init(|| {
            with_bearing_kerning(epaint_default_fonts::UBUNTU_LIGHT, latin1_printable())
                .unwrap_or_else(|| epaint_default_fonts::UBUNTU_LIGHT.to_vec())
        })
        .as_slice()
}

/// Registers the embedded font once per process (later calls return the first outcome).
/// Every plotting entry point calls it before drawing, because plotters measures text for
/// layout even when it writes SVG.
///
/// # Errors
/// Only if the embedded TTF fails to parse, which the tests rule out.
pub fn ensure_registered() -> anyhow::Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        // Bold and italic fall back to Normal inside plotters; only one face is embedded.
        register_font(FAMILY, FontStyle::Normal, font_bytes()).is_ok()
    });
    if ok { Ok(()) } else { anyhow::bail!("the embedded plot font (Ubuntu Light) did not parse") }
}

/// Printable ASCII and Latin-1 (`°`, `±`, `×`, accented letters).
fn latin1_printable() -> impl Iterator<Item = char> {
    (' '..='~').chain('\u{a0}'..='\u{ff}')
}

// ---------------------------------------------------------------------------------------
// Minimal TrueType reading and writing (OpenType spec: table directory, `cmap` format 4,
// `head`, `loca`, `glyf`, `kern` format 0). Every read is bounds-checked; a malformed font
// gives `None`, never a panic.

fn u16_at(d: &[u8], off: usize) -> Option<u16> {
    Some(u16::from_be_bytes([*d.get(off)?, *d.get(off + 1)?]))
}

fn i16_at(d: &[u8], off: usize) -> Option<i16> {
    u16_at(d, off).map(|v| v as i16)
}

fn u32_at(d: &[u8], off: usize) -> Option<u32> {
    Some(u32::from_be_bytes(d.get(off..off + 4)?.try_into().ok()?))
}

/// A table directory entry.
#[derive(Debug, Clone, Copy)]
struct TableRecord {
    tag: [u8; 4],
    offset: usize,
    len: usize,
}

fn table_records(ttf: &[u8]) -> Option<Vec<TableRecord>> {
    let n = u16_at(ttf, 4)? as usize;
    (0..n)
        .map(|i| {
            let at = 12 + 16 * i;
            let tag = ttf.get(at..at + 4)?.try_into().ok()?;
            let offset = u32_at(ttf, at + 8)? as usize;
            let len = u32_at(ttf, at + 12)? as usize;
            ttf.get(offset..offset + len)?;
            Some(TableRecord { tag, offset, len })
        })
        .collect()
}

fn table<'a>(ttf: &'a [u8], records: &[TableRecord], tag: &[u8; 4]) -> Option<&'a [u8]> {
    let r = records.iter().find(|r| &r.tag == tag)?;
    ttf.get(r.offset..r.offset + r.len)
}

/// Glyph id of `c` from a Unicode BMP `cmap` subtable in format 4; `None` for unmapped.
fn glyph_id(cmap: &[u8], c: char) -> Option<u16> {
    let code = u16::try_from(c as u32).ok()?;
    let n = u16_at(cmap, 2)? as usize;
    let sub = (0..n).find_map(|i| {
        let (platform, encoding) = (u16_at(cmap, 4 + 8 * i)?, u16_at(cmap, 6 + 8 * i)?);
        let off = u32_at(cmap, 8 + 8 * i)? as usize;
        let unicode_bmp = (platform == 3 && encoding == 1) || platform == 0;
        (unicode_bmp && u16_at(cmap, off)? == 4).then_some(off)
    })?;
    let seg_x2 = u16_at(cmap, sub + 6)? as usize;
    let ends = sub + 14;
    let starts = ends + seg_x2 + 2;
    let deltas = starts + seg_x2;
    let range_offsets = deltas + seg_x2;
    for s in 0..seg_x2 / 2 {
        if u16_at(cmap, ends + 2 * s)? < code {
            continue;
        }
        let start = u16_at(cmap, starts + 2 * s)?;
        if start > code {
            return None;
        }
        let delta = u16_at(cmap, deltas + 2 * s)?;
        let ro_at = range_offsets + 2 * s;
        let ro = u16_at(cmap, ro_at)? as usize;
        let gid = if ro == 0 {
            code.wrapping_add(delta)
        } else {
            let g = u16_at(cmap, ro_at + ro + 2 * (code - start) as usize)?;
            if g == 0 {
                return None;
            }
            g.wrapping_add(delta)
        };
        return (gid != 0).then_some(gid);
    }
    None
}

/// `xMin` of glyph `gid` from its `glyf` header, 0 for a glyph without outline (space).
fn glyph_x_min(head: &[u8], loca: &[u8], glyf: &[u8], gid: u16) -> Option<i16> {
    let g = gid as usize;
    let (start, end) = if i16_at(head, 50)? == 0 {
        (u16_at(loca, 2 * g)? as usize * 2, u16_at(loca, 2 * g + 2)? as usize * 2)
    } else {
        (u32_at(loca, 4 * g)? as usize, u32_at(loca, 4 * g + 4)? as usize)
    };
    if end <= start {
        return Some(0);
    }
    i16_at(glyf, start + 2)
}

/// A `kern` table (version 0, one horizontal format-0 subtable) with the pair
/// `xMin(b) − xMin(a)` for every two glyphs of `chars` whose bearings differ.
fn bearing_kern_table(
    ttf: &[u8],
    records: &[TableRecord],
    chars: impl Iterator<Item = char>,
) -> Option<Vec<u8>> {
    let (cmap, head) = (table(ttf, records, b"cmap")?, table(ttf, records, b"head")?);
    let (loca, glyf) = (table(ttf, records, b"loca")?, table(ttf, records, b"glyf")?);
    let mut glyphs: Vec<(u16, i16)> = Vec::new();
    for c in chars {
        if let Some(gid) = glyph_id(cmap, c) {
            glyphs.push((gid, glyph_x_min(head, loca, glyf, gid)?));
        }
    }
    // Sorted by glyph id, so the pairs come out in the order the format requires.
    glyphs.sort_unstable();
    glyphs.dedup_by_key(|g| g.0);
    let mut pairs: Vec<(u16, u16, i16)> = Vec::new();
    for &(a, xa) in &glyphs {
        for &(b, xb) in &glyphs {
            let v = xb as i32 - xa as i32;
            if a != b && v != 0 {
                pairs.push((a, b, i16::try_from(v).ok()?));
            }
        }
    }
    let n = u16::try_from(pairs.len()).ok()?;
    // Binary-search helpers of the format: the largest power of two ≤ n, times 6 bytes.
    let pow = if n == 0 { 0 } else { 1u16 << (15 - n.leading_zeros()) };
    let search_range = pow.saturating_mul(6);
    let entry_selector = if pow == 0 { 0 } else { pow.trailing_zeros() as u16 };
    let range_shift = n.saturating_mul(6).saturating_sub(search_range);
    let sub_len = 14 + 6 * pairs.len();
    let mut t = Vec::with_capacity(4 + sub_len);
    for v in [0u16, 1, 0] {
        t.extend_from_slice(&v.to_be_bytes()); // table version, 1 subtable, subtable version
    }
    // A lone subtable may be longer than its u16 length field says; readers use the rest.
    t.extend_from_slice(&(sub_len.min(0xffff) as u16).to_be_bytes());
    // Coverage: format 0 in the high byte, bit 0 = horizontal.
    t.extend_from_slice(&0x0001u16.to_be_bytes());
    for v in [n, search_range, entry_selector, range_shift] {
        t.extend_from_slice(&v.to_be_bytes());
    }
    for (a, b, v) in pairs {
        t.extend_from_slice(&a.to_be_bytes());
        t.extend_from_slice(&b.to_be_bytes());
        t.extend_from_slice(&v.to_be_bytes());
    }
    Some(t)
}

/// The font `ttf` with a bearing `kern` table for `chars` added (replacing any existing
/// one). `None` if the font cannot be read.
fn with_bearing_kerning(ttf: &[u8], chars: impl Iterator<Item = char>) -> Option<Vec<u8>> {
    let records = table_records(ttf)?;
    let kern = bearing_kern_table(ttf, &records, chars)?;
    let mut tables: Vec<([u8; 4], &[u8])> = records
        .iter()
        .filter(|r| &r.tag != b"kern")
        .map(|r| Some((r.tag, ttf.get(r.offset..r.offset + r.len)?)))
        .collect::<Option<_>>()?;
    tables.push((*b"kern", kern.as_slice()));
    // Readers binary-search the directory, so it must be sorted by tag.
    tables.sort_by_key(|&(tag, _)| tag);

    let n = u16::try_from(tables.len()).ok()?;
    let pow = 1u16 << (15 - n.leading_zeros());
    let mut out = Vec::with_capacity(ttf.len() + kern.len() + 64);
    out.extend_from_slice(ttf.get(0..4)?); // sfnt version
    for v in [n, pow * 16, pow.trailing_zeros() as u16, n * 16 - pow * 16] {
        out.extend_from_slice(&v.to_be_bytes());
    }
    let mut offset = 12 + 16 * tables.len();
    let mut body = Vec::new();
    for &(tag, data) in &tables {
        out.extend_from_slice(&tag);
        out.extend_from_slice(&checksum(data).to_be_bytes());
        out.extend_from_slice(&u32::try_from(offset).ok()?.to_be_bytes());
        out.extend_from_slice(&u32::try_from(data.len()).ok()?.to_be_bytes());
        body.extend_from_slice(data);
        // Tables start on 4-byte boundaries.
        let padded = data.len().div_ceil(4) * 4;
        body.resize(body.len() + padded - data.len(), 0);
        offset += padded;
    }
    out.extend_from_slice(&body);
    Some(out)
}

/// The table checksum: the sum of its big-endian u32 words, zero-padded.
fn checksum(data: &[u8]) -> u32 {
    data.chunks(4).fold(0u32, |sum, w| {
        let mut word = [0u8; 4];
        word[..w.len()].copy_from_slice(w);
        sum.wrapping_add(u32::from_be_bytes(word))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;
    use plotters::style::{IntoFont, TextStyle};

    #[test]
    fn embedded_font_registers_and_measures_text() {
        ensure_registered().unwrap();
        ensure_registered().unwrap();
        let style: TextStyle<'_> = (family(), 20.0).into_font().into();
        let (w_short, h) = style.font.box_size("i").unwrap();
        let (w_long, _) = style.font.box_size("mace exploration").unwrap();
        assert!(h > 0 && w_long > 5 * w_short, "short {w_short}, long {w_long}, h {h}");
    }

    #[test]
    fn the_patch_adds_a_kern_table_and_keeps_glyphs() {
        let original = epaint_default_fonts::UBUNTU_LIGHT;
        let patched = with_bearing_kerning(original, latin1_printable()).unwrap();
        assert_eq!(font_bytes(), patched.as_slice(), "the registered font is the patched one");
        let (ro, rp) = (table_records(original).unwrap(), table_records(&patched).unwrap());
        assert_eq!(rp.len(), ro.len() + 1);
        assert!(rp.windows(2).all(|w| w[0].tag < w[1].tag), "directory sorted by tag");
        for r in &ro {
            assert_eq!(table(original, &ro, &r.tag), table(&patched, &rp, &r.tag));
        }
        // '1' and '0' are mapped, have different bearings, and their pair is in the table.
        let cmap = table(&patched, &rp, b"cmap").unwrap();
        let (g1, g0) = (glyph_id(cmap, '1').unwrap(), glyph_id(cmap, '0').unwrap());
        let (head, loca, glyf) = (
            table(&patched, &rp, b"head").unwrap(),
            table(&patched, &rp, b"loca").unwrap(),
            table(&patched, &rp, b"glyf").unwrap(),
        );
        let (x1, x0) = (
            glyph_x_min(head, loca, glyf, g1).unwrap(),
            glyph_x_min(head, loca, glyf, g0).unwrap(),
        );
        assert!(x1 > x0 + 40, "'1' has the wider bearing: {x1} vs {x0}");
        let kern = table(&patched, &rp, b"kern").unwrap();
        let n = u16_at(kern, 10).unwrap() as usize;
        let found = (0..n).any(|i| {
            let at = 18 + 6 * i;
            u16_at(kern, at) == Some(g1)
                && u16_at(kern, at + 2) == Some(g0)
                && i16_at(kern, at + 4) == Some(x0 - x1)
        });
        assert!(found, "pair ('1', '0') = xMin(0) - xMin(1)");
        assert_eq!(glyph_id(cmap, ' ').map(|g| glyph_x_min(head, loca, glyf, g)), Some(Some(0)));
        assert!(with_bearing_kerning(&original[..100], latin1_printable()).is_none());
    }

    /// Advance width of glyph `gid` in font units (`hhea` + `hmtx`).
    fn advance(ttf: &[u8], gid: u16) -> i32 {
        let records = table_records(ttf).unwrap();
        let hhea = table(ttf, &records, b"hhea").unwrap();
        let hmtx = table(ttf, &records, b"hmtx").unwrap();
        let long = u16_at(hhea, 34).unwrap().min(gid + 1) as usize;
        u16_at(hmtx, 4 * (long - 1)).unwrap() as i32
    }

    /// Ink extent `(xMin, xMax)` and advance of `c`, in font units.
    fn metrics(c: char) -> (i32, i32, i32) {
        let ttf = epaint_default_fonts::UBUNTU_LIGHT;
        let r = table_records(ttf).unwrap();
        let gid = glyph_id(table(ttf, &r, b"cmap").unwrap(), c).unwrap();
        let (loca, glyf) = (table(ttf, &r, b"loca").unwrap(), table(ttf, &r, b"glyf").unwrap());
        let head = table(ttf, &r, b"head").unwrap();
        let x_min = glyph_x_min(head, loca, glyf, gid).unwrap() as i32;
        // `xMax` follows `xMin` and `yMin` in the glyph header.
        let start = if i16_at(head, 50).unwrap() == 0 {
            u16_at(loca, 2 * gid as usize).unwrap() as usize * 2
        } else {
            u32_at(loca, 4 * gid as usize).unwrap() as usize
        };
        let x_max = i16_at(glyf, start + 6).unwrap() as i32;
        (x_min, x_max, advance(ttf, gid))
    }

    /// The ink runs `(first, last)` column of `label` drawn at `SIZE_PX` in `family`: one
    /// run per glyph for digits, which never touch.
    const SIZE_PX: f64 = 100.0;
    fn ink_runs(family_name: &'static str, label: &str) -> Vec<(i32, i32)> {
        let (w, h) = (400u32, 160u32);
        let mut buf = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            let style = (FontFamily::Name(family_name), SIZE_PX).into_font().color(&BLACK);
            root.draw(&Text::new(label, (10, 40), style)).unwrap();
            root.present().unwrap();
        }
        let inked = |x: u32| (0..h).any(|y| buf[((y * w + x) * 3) as usize] < 128);
        let mut runs: Vec<(i32, i32)> = Vec::new();
        for x in 1..w - 1 {
            if inked(x) && !inked(x - 1) {
                runs.push((x as i32, x as i32));
            }
            if let Some(r) = runs.last_mut().filter(|_| inked(x)) {
                r.1 = x as i32;
            }
        }
        runs
    }

    #[test]
    fn digits_are_spaced_by_their_bearings() {
        ensure_registered().unwrap();
        register_font("mace-test-unpatched", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
            .map_err(|_| "font")
            .unwrap();
        // The white gaps in "010" as the font designs them: the rest of the first glyph's
        // advance after its ink, plus the next glyph's bearing. ab_glyph scales font units
        // by size / (ascender − descender).
        let records = table_records(epaint_default_fonts::UBUNTU_LIGHT).unwrap();
        let hhea = table(epaint_default_fonts::UBUNTU_LIGHT, &records, b"hhea").unwrap();
        let height = (i16_at(hhea, 4).unwrap() as i32 - i16_at(hhea, 6).unwrap() as i32) as f64;
        let px = |units: i32| units as f64 * SIZE_PX / height;
        let ((min0, max0, adv0), (min1, max1, adv1)) = (metrics('0'), metrics('1'));
        let want = [px(adv0 - max0 + min1), px(adv1 - max1 + min0)];
        let gaps = |r: &[(i32, i32)]| [(r[1].0 - r[0].1 - 1) as f64, (r[2].0 - r[1].1 - 1) as f64];
        let fixed = ink_runs(FAMILY, "010");
        let broken = ink_runs("mace-test-unpatched", "010");
        assert_eq!((fixed.len(), broken.len()), (3, 3), "{fixed:?} {broken:?}");
        let (fixed, broken) = (gaps(&fixed), gaps(&broken));
        // Pixel rounding and anti-aliasing move an edge by a pixel or so; the dropped bearing
        // difference of '1' and '0' is about 4 px at this size.
        for k in 0..2 {
            assert!((fixed[k] - want[k]).abs() <= 2.0, "gap {k}: {fixed:?}, want {want:?}");
        }
        assert!(
            (0..2).any(|k| (broken[k] - want[k]).abs() > 3.0),
            "without the patch the gaps are off: {broken:?}, want {want:?}"
        );
    }
}
