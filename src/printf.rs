//! C `printf` for one numeric value, byte-for-byte as glibc prints it.
//!
//! LAMMPS formats thermo columns, dump columns, `format`-style variables and `$(expr:%fmt)`
//! with C format strings; matching its output exactly means matching glibc's rounding
//! (exact decimal value of the double, ties to even) and its layout rules for `%g`.
//! A format holds literal text, `%%`, and exactly one conversion
//! `%[flags][width][.precision][length]conv` with flags `- + space 0 #`, length modifiers
//! `h l ll L q j z t` (accepted and ignored) and conversions `g G e E f F d i u x X o`.
//! To add a conversion: extend `Conv`, `parse_conv` and the `match` in `render`.

/// One parsed conversion specification.
#[derive(Clone, Copy, Debug, Default)]
struct Spec {
    minus: bool,
    plus: bool,
    space: bool,
    zero: bool,
    alt: bool,
    width: usize,
    prec: Option<usize>,
    conv: u8,
}

/// A format split around its single conversion.
struct Format {
    before: String,
    spec: Spec,
    after: String,
}

fn parse(fmt: &str) -> Result<Format, String> {
    let b = fmt.as_bytes();
    let mut before = String::new();
    let mut after = String::new();
    let mut spec: Option<Spec> = None;
    let mut i = 0;
    let mut lit_start = 0;
    while i < b.len() {
        if b[i] != b'%' {
            i += 1;
            continue;
        }
        let out = if spec.is_none() {
            &mut before
        } else {
            &mut after
        };
        out.push_str(&fmt[lit_start..i]);
        if b.get(i + 1) == Some(&b'%') {
            out.push('%');
            i += 2;
            lit_start = i;
            continue;
        }
        if spec.is_some() {
            return Err(format!("format '{fmt}' has more than one conversion"));
        }
        let (s, end) = parse_conv(fmt, i + 1)?;
        spec = Some(s);
        i = end;
        lit_start = i;
    }
    let out = if spec.is_none() {
        &mut before
    } else {
        &mut after
    };
    out.push_str(&fmt[lit_start..]);
    match spec {
        Some(spec) => Ok(Format {
            before,
            spec,
            after,
        }),
        None => Err(format!("format '{fmt}' has no % conversion")),
    }
}

fn parse_conv(fmt: &str, mut i: usize) -> Result<(Spec, usize), String> {
    let b = fmt.as_bytes();
    let mut s = Spec::default();
    while let Some(&c) = b.get(i) {
        match c {
            b'-' => s.minus = true,
            b'+' => s.plus = true,
            b' ' => s.space = true,
            b'0' => s.zero = true,
            b'#' => s.alt = true,
            _ => break,
        }
        i += 1;
    }
    let digits = |i: &mut usize| -> usize {
        let mut n = 0usize;
        while let Some(&c) = b.get(*i) {
            if !c.is_ascii_digit() {
                break;
            }
            n = n.saturating_mul(10).saturating_add((c - b'0') as usize);
            *i += 1;
        }
        n
    };
    s.width = digits(&mut i);
    if b.get(i) == Some(&b'.') {
        i += 1;
        s.prec = Some(digits(&mut i));
    }
    while let Some(&c) = b.get(i) {
        if matches!(c, b'h' | b'l' | b'L' | b'q' | b'j' | b'z' | b't') {
            i += 1;
        } else {
            break;
        }
    }
    match b.get(i) {
        Some(&c) if b"gGeEfFdiuxXo".contains(&c) => {
            s.conv = c;
            Ok((s, i + 1))
        }
        Some(_) => {
            let c = fmt[i..].chars().next().unwrap_or('?');
            Err(format!(
                "unsupported conversion '%{c}' in format '{fmt}' (known: g G e E f F d i u x X o)"
            ))
        }
        None => Err(format!("format '{fmt}' ends inside a % conversion")),
    }
}

/// A format parsed once, to format many values (the columns of a dump).
pub struct Printf(Format);

impl Printf {
    pub fn parse(fmt: &str) -> Result<Printf, String> {
        parse(fmt).map(Printf)
    }
    /// Append one floating-point value; integer conversions truncate toward zero (a C cast).
    pub fn push_number(&self, out: &mut String, v: f64) {
        let f = &self.0;
        out.push_str(&f.before);
        if is_int_conv(f.spec.conv) {
            out.push_str(&render_int(&f.spec, v as i64));
        } else {
            out.push_str(&render_float(&f.spec, v));
        }
        out.push_str(&f.after);
    }
    /// Append one integer; float conversions print it as a double.
    pub fn push_int(&self, out: &mut String, i: i64) {
        let f = &self.0;
        out.push_str(&f.before);
        if is_int_conv(f.spec.conv) {
            out.push_str(&render_int(&f.spec, i));
        } else {
            out.push_str(&render_float(&f.spec, i as f64));
        }
        out.push_str(&f.after);
    }
}

/// Format one floating-point value, e.g. `format_number("%12.8g", x)`.
/// Integer conversions (`%d`) truncate the value toward zero, as a C cast does.
pub fn format_number(fmt: &str, v: f64) -> Result<String, String> {
    let mut s = String::new();
    Printf::parse(fmt)?.push_number(&mut s, v);
    Ok(s)
}

/// Format one integer, e.g. `format_int("%8d", step)`; float conversions print it as a double.
pub fn format_int(fmt: &str, i: i64) -> Result<String, String> {
    let mut s = String::new();
    Printf::parse(fmt)?.push_int(&mut s, i);
    Ok(s)
}

/// Check a format without formatting anything (for input validation).
pub fn check_format(fmt: &str) -> Result<(), String> {
    parse(fmt).map(|_| ())
}

fn is_int_conv(c: u8) -> bool {
    matches!(c, b'd' | b'i' | b'u' | b'x' | b'X' | b'o')
}

fn sign_of(s: &Spec, negative: bool) -> &'static str {
    if negative {
        "-"
    } else if s.plus {
        "+"
    } else if s.space {
        " "
    } else {
        ""
    }
}

/// Place sign + digits in the field: left-justified, zero-padded or space-padded.
fn pad(s: &Spec, sign: &str, prefix: &str, digits: &str, zero_ok: bool) -> String {
    let len = sign.len() + prefix.len() + digits.len();
    if len >= s.width {
        return format!("{sign}{prefix}{digits}");
    }
    let fill = s.width - len;
    if s.minus {
        format!("{sign}{prefix}{digits}{}", " ".repeat(fill))
    } else if s.zero && zero_ok {
        format!("{sign}{prefix}{}{digits}", "0".repeat(fill))
    } else {
        format!("{}{sign}{prefix}{digits}", " ".repeat(fill))
    }
}

fn render_int(s: &Spec, i: i64) -> String {
    let (neg, mag) = match s.conv {
        b'd' | b'i' => (i < 0, i.unsigned_abs()),
        _ => (false, i as u64),
    };
    let mut digits = match s.conv {
        b'x' => format!("{mag:x}"),
        b'X' => format!("{mag:X}"),
        b'o' => format!("{mag:o}"),
        _ => mag.to_string(),
    };
    if let Some(p) = s.prec {
        if p == 0 && mag == 0 {
            digits.clear();
        } else if digits.len() < p {
            digits = format!("{}{digits}", "0".repeat(p - digits.len()));
        }
    }
    let mut prefix = "";
    if s.alt && mag != 0 {
        match s.conv {
            b'x' => prefix = "0x",
            b'X' => prefix = "0X",
            b'o' if !digits.starts_with('0') => prefix = "0",
            _ => {}
        }
    }
    let sign = if matches!(s.conv, b'd' | b'i') {
        sign_of(s, neg)
    } else {
        ""
    };
    pad(s, sign, prefix, &digits, s.prec.is_none())
}

fn render_float(s: &Spec, v: f64) -> String {
    let upper = s.conv.is_ascii_uppercase();
    let sign = sign_of(s, v.is_sign_negative());
    if !v.is_finite() {
        let t = if v.is_nan() { "nan" } else { "inf" };
        let t = if upper {
            t.to_ascii_uppercase()
        } else {
            t.to_string()
        };
        return pad(s, sign, "", &t, false);
    }
    let a = v.abs();
    let p = s.prec.unwrap_or(6);
    let mut body = match s.conv {
        b'f' | b'F' => fixed(a, p, s.alt),
        b'e' | b'E' => expo(a, p, s.alt),
        _ => general(a, p, s.alt),
    };
    if upper {
        body = body.to_ascii_uppercase();
    }
    pad(s, sign, "", &body, true)
}

/// `%f` of a non-negative value: Rust's fixed formatting is exact with ties to even, as glibc.
fn fixed(a: f64, p: usize, alt: bool) -> String {
    let mut t = format!("{a:.p$}");
    if alt && p == 0 {
        t.push('.');
    }
    t
}

/// Mantissa and decimal exponent of `a` printed with `p` digits after the point.
fn expo_parts(a: f64, p: usize) -> (String, i32) {
    let t = format!("{a:.p$e}");
    let (m, e) = t.split_once('e').unwrap_or((&t, "0"));
    (m.to_string(), e.parse().unwrap_or(0))
}

fn exp_suffix(e: i32) -> String {
    let sign = if e < 0 { '-' } else { '+' };
    format!("e{sign}{:02}", e.unsigned_abs())
}

fn expo(a: f64, p: usize, alt: bool) -> String {
    let (mut m, e) = expo_parts(a, p);
    if alt && p == 0 {
        m.push('.');
    }
    m + &exp_suffix(e)
}

/// `%g`: the C standard's rule (style e if X < -4 or X >= P, else f), then drop trailing zeros.
fn general(a: f64, p: usize, alt: bool) -> String {
    let p = p.max(1);
    let (m, x) = expo_parts(a, p - 1);
    let x = if a == 0.0 { 0 } else { x };
    if x < -4 || x >= p as i32 {
        let m = if alt { with_point(m) } else { strip_zeros(m) };
        m + &exp_suffix(x)
    } else {
        let f = format!("{a:.*}", (p as i32 - 1 - x) as usize);
        if alt {
            with_point(f)
        } else {
            strip_zeros(f)
        }
    }
}

fn with_point(mut t: String) -> String {
    if !t.contains('.') {
        t.push('.');
    }
    t
}

fn strip_zeros(t: String) -> String {
    if !t.contains('.') {
        return t;
    }
    t.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(fmt: &str, v: f64) -> String {
        format_number(fmt, v).unwrap()
    }

    #[test]
    fn g_switches_between_fixed_and_exponent_as_glibc() {
        assert_eq!(f("%g", 1e-5), "1e-05");
        assert_eq!(f("%g", 123456.7), "123457");
        assert_eq!(f("%g", 1234567.0), "1.23457e+06");
        assert_eq!(f("%g", 0.0001), "0.0001");
        assert_eq!(f("%g", 0.0), "0");
        assert_eq!(f("%g", -0.0), "-0");
        assert_eq!(f("%g", 100000.0), "100000");
        assert_eq!(f("%g", 999999.5), "1e+06");
        assert_eq!(f("%g", 1e100), "1e+100");
        assert_eq!(f("%#g", 1.0), "1.00000");
        assert_eq!(f("%.0g", 2.5), "2");
        assert_eq!(f("%G", 1e-10), "1E-10");
    }

    #[test]
    fn widths_flags_and_literals() {
        assert_eq!(f("%12.8g", std::f64::consts::PI), "   3.1415927");
        assert_eq!(f("%-8.3f|", 2.0), "2.000   |");
        assert_eq!(f("%+08.2f", 3.25), "+0003.25");
        assert_eq!(f("% .3e", 12345.0), " 1.234e+04");
        assert_eq!(f("x=%d%%", 3.9), "x=3%");
        assert_eq!(f("%d", -3.9), "-3");
        assert_eq!(f("%05d", -42.0), "-0042");
        assert_eq!(f("%.3d", 7.0), "007");
        assert_eq!(f("%10.4f", 2f64.sqrt()), "    1.4142");
        assert_eq!(f("%08g", f64::INFINITY), "     inf");
        assert_eq!(f("%e", f64::NAN), "nan");
        assert_eq!(f("%e", -f64::NAN), "-nan");
        assert_eq!(format_int("%8ld", 1234).unwrap(), "    1234");
        assert_eq!(format_int("%x", 255).unwrap(), "ff");
        assert_eq!(format_int("%g", 1234567).unwrap(), "1.23457e+06");
    }

    #[test]
    fn bad_formats_are_errors() {
        assert!(format_number("%s", 1.0).is_err());
        assert!(format_number("abc", 1.0).is_err());
        assert!(format_number("%g %g", 1.0).is_err());
        assert!(format_number("%5.", 1.0).is_err());
    }

    /// Expected strings were produced by python's `'%fmt' % v` (which follows C) and checked
    /// against glibc printf for a sample: ties, subnormals, huge and tiny values.
    #[test]
    fn matches_c_printf_table() {
        let cases: &[(&str, f64, &str)] = &[
            ("%.2f", 0.125, "0.12"),
            ("%.2f", 0.375, "0.38"),
            ("%.0f", 0.5, "0"),
            ("%.0f", 1.5, "2"),
            ("%.0f", 2.5, "2"),
            ("%.1f", 0.25, "0.2"),
            ("%.3f", 1.0005, "1.000"),
            ("%.3f", 2.0005, "2.001"),
            ("%f", 1e20, "100000000000000000000.000000"),
            ("%f", 1e-7, "0.000000"),
            ("%.20g", 0.1, "0.10000000000000000555"),
            ("%.20g", 1.0 / 3.0, "0.33333333333333331483"),
            ("%.20g", 1e-20, "9.9999999999999994515e-21"),
            ("%.15g", 1.0 / 3.0, "0.333333333333333"),
            ("%.15g", 1e-20, "1e-20"),
            ("%20.15g", 1.0 / 3.0, "   0.333333333333333"),
            ("%g", 5e-324, "4.94066e-324"),
            ("%e", 5e-324, "4.940656e-324"),
            ("%g", 1.7976931348623157e308, "1.79769e+308"),
            ("%.3e", 9.9995, "9.999e+00"),
            ("%.3e", 9.9996, "1.000e+01"),
            ("%g", 0.00001234, "1.234e-05"),
            ("%g", 0.0001234, "0.0001234"),
            ("%.10g", 123456789012.0, "1.23456789e+11"),
            ("%.12g", 123456789012.0, "123456789012"),
            ("%-12.4e|", -1.5, "-1.5000e+00 |"),
            ("%#.0e", 3.0, "3.e+00"),
            ("%#.0f", 3.0, "3."),
            ("%#.3g", 100.0, "100."),
            ("%#g", 0.0, "0.00000"),
            ("%g", 2.5e-5, "2.5e-05"),
            ("%.1g", 0.95, "0.9"),
            ("%.1g", 0.96, "1"),
            ("%.2g", 99.5, "1e+02"),
            ("%14.6E", 6.02214076e23, "  6.022141E+23"),
        ];
        for (fmt, v, want) in cases {
            assert_eq!(&f(fmt, *v), want, "format {fmt} of {v:e}");
        }
    }
}
