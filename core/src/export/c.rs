//! The controller as C99: `NAME.h` (sizes, state struct, init/reset/step) and `NAME.c`
//! (the matrices as `static const` arrays and the step), with no allocation, no global
//! state and no library calls. Compiling with `-DNAME_FLOAT` makes every number a
//! `float`, with K in the modal form of [`modal`] when that realisation is well defined.
//!
//! The step computes each product with four partial sums in the order of
//! [`crate::h2::ControllerRuntime`], so the double build repeats the Rust controller's
//! rounding. The ring buffer holds r(k−N) … r(k−1) once, oldest at `head`; the FIR part
//! walks it from `head`, wrapping at the end, so no sample is ever shifted.

use super::modal;
use super::text::{number, prefixed, wrapped};
use super::{File, Runnable};
use crate::linalg::row_major;

/// `NAME.h` and `NAME.c`.
pub fn generate(r: &Runnable, name: &str) -> Vec<File> {
    let sizes = Sizes::of(r);
    vec![
        File { name: format!("{name}.h"), contents: header(r, name, &sizes) },
        File { name: format!("{name}.c"), contents: source(r, name, &sizes) },
    ]
}

/// The dimensions the code is written for.
struct Sizes {
    nx: usize,
    ny: usize,
    nr: usize,
    nu: usize,
    /// Ring buffer length N (0: none).
    taps: usize,
    /// Rows of v.
    nv: usize,
    /// Length of ζ = [y; r(k−N); r(k); v].
    nz: usize,
}

impl Sizes {
    fn of(r: &Runnable) -> Self {
        let k = &r.controller;
        Sizes {
            nx: r.order(),
            ny: k.measurements,
            nr: k.previewed,
            nu: r.controls(),
            taps: r.taps(),
            nv: r.fir_rows(),
            nz: r.zeta(),
        }
    }

    /// Whether the state has a ring buffer.
    fn ring(&self) -> bool {
        self.taps > 0 && self.nr > 0
    }
}

/// An array parameter `const T name[SIZE]`, or a pointer when the size is 0 (C has no
/// zero-length arrays).
fn param(konst: &str, real: &str, pname: &str, macro_name: &str, size: usize) -> String {
    if size == 0 { format!("{konst}{real} *{pname}") } else { format!("{konst}{real} {pname}[{macro_name}]") }
}

fn step_signature(name: &str, s: &Sizes) -> String {
    let real = format!("{name}_real");
    format!(
        "void {name}_step({name}_state *s, {}, {}, {})",
        param("const ", &real, "y", &format!("{name}_NY"), s.ny),
        param("const ", &real, "r_new", &format!("{name}_NR"), s.nr),
        param("", &real, "u", &format!("{name}_NU"), s.nu),
    )
}

fn header(r: &Runnable, name: &str, s: &Sizes) -> String {
    let guard = format!("{}_H", name.to_ascii_uppercase());
    let mut fields = Vec::new();
    if s.nx > 0 {
        fields.push(format!("    {name}_real x[{name}_NX];            /* controller state xi */"));
    }
    if s.ring() {
        fields
            .push(format!("    {name}_real ring[{name}_N * {name}_NR];  /* r(k-N) ... r(k-1), the oldest at head */"));
    }
    fields.push("    unsigned int head;                  /* slot of r(k-N) in ring */".to_string());
    format!(
        "/*\n{description}\n *\n * Use: {name}_state s; {name}_init(&s); then once per sample {name}_step(&s, y, r_new, u).\n * Build: cc -std=c99 -c {name}.c (add -D{name}_FLOAT to compute in float, with K in modal form where\n * that realisation is accurate: see {name}.c).\n */\n\
         #ifndef {guard}\n#define {guard}\n\n\
         #ifdef {name}_FLOAT\ntypedef float {name}_real;\n#else\ntypedef double {name}_real;\n#endif\n\n\
         #define {name}_NY {ny}  /* measurements y */\n\
         #define {name}_NR {nr}  /* previewed channels r */\n\
         #define {name}_NU {nu}  /* controls u */\n\
         #define {name}_NX {nx}  /* controller order n_K */\n\
         #define {name}_N {taps}  /* ring-buffer length (samples of r kept) */\n\
         #define {name}_PREVIEW {preview}  /* r_new is this many samples ahead of the plant */\n\
         #define {name}_TS {ts}  /* sample time (s) */\n\n\
         typedef struct {{\n{fields}\n}} {name}_state;\n\n\
         /* Zero state: the controller at rest, r(k-N) ... r(k-1) = 0. */\n\
         void {name}_init({name}_state *s);\n\n\
         /* Back to the zero state (same as {name}_init). */\n\
         void {name}_reset({name}_state *s);\n\n\
         /* One sample: reads y and r_new = r(k), writes u(k), advances the state. */\n\
         {signature};\n\n#endif /* {guard} */\n",
        description = prefixed(&r.description(name), " * "),
        ny = s.ny,
        nr = s.nr,
        nu = s.nu,
        nx = s.nx,
        taps = s.taps,
        preview = r.provenance.preview,
        ts = number(r.provenance.ts),
        fields = fields.join("\n"),
        signature = step_signature(name, s),
    )
}

/// A `static const` array of `values` with a comment line above it.
fn array(name: &str, what: &str, ident: &str, values: &[f64]) -> String {
    format!(
        "/* {what} */\nstatic const {name}_real {ident}[{len}] = {{\n{body}\n}};\n",
        len = values.len(),
        body = wrapped(values, 4, "    ", ",\n")
    )
}

fn source(r: &Runnable, name: &str, s: &Sizes) -> String {
    let k = r.k_matrix();
    let (cols, np) = (s.nx + s.nz, s.taps * s.nr);
    let mut out = format!(
        "/* {name}.c: see {name}.h. Generated by Preview Lab {version} from the design with hash {hash}. */\n\
         #include \"{name}.h\"\n\n",
        version = r.provenance.version,
        hash = r.provenance.design_hash,
    );
    let what =
        format!("K = [A B; C D], {}x{} row-major, on [xi; y; r(k-N); r(k); v] -> [xi(k+1); u(k)]", s.nx + s.nu, cols);
    let k_array = array(name, &what, &format!("{name}_K"), &row_major(&k));
    out += &match modal::float_k(r) {
        Some(modal) => format!(
            "#ifdef {name}_FLOAT\n{}#else\n{k_array}#endif\n",
            array(
                name,
                &format!(
                    "{what}, in modal form (xi = V xi_m, A block diagonal): float's rounding of these coefficients moves each pole only by its own rounding"
                ),
                &format!("{name}_K"),
                &row_major(&modal),
            )
        ),
        None => k_array,
    };
    if s.nv > 0 && np > 0 {
        out += "\n";
        out += &array(
            name,
            &format!("F, {}x{} row-major: v = F [r(k-N); ...; r(k-1)]", s.nv, np),
            &format!("{name}_F"),
            &row_major(&r.controller.fir),
        );
    }
    out += &dot_functions(name, s);
    out += &format!(
        "\nvoid {name}_init({name}_state *s)\n{{\n    {name}_reset(s);\n}}\n\n\
         void {name}_reset({name}_state *s)\n{{\n{reset}    s->head = 0u;\n}}\n\n",
        reset = reset_body(s),
    );
    out += &step_body(name, s, cols, np);
    out
}

fn reset_body(s: &Sizes) -> String {
    let mut body = String::new();
    if s.nx > 0 || s.ring() {
        body += "    unsigned int i;\n";
    }
    if s.nx > 0 {
        body += &format!("    for (i = 0u; i < {}u; ++i) {{\n        s->x[i] = 0;\n    }}\n", s.nx);
    }
    if s.ring() {
        body += &format!("    for (i = 0u; i < {}u; ++i) {{\n        s->ring[i] = 0;\n    }}\n", s.taps * s.nr);
    }
    body
}

/// The two products: a contiguous dot product and one over the ring buffer from `head`.
fn dot_functions(name: &str, s: &Sizes) -> String {
    let dot = format!(
        "\n/* sum a[t] b[t], t < n, with four partial sums (the Rust controller's order). */\n\
         static {name}_real {name}_dot(const {name}_real *a, const {name}_real *b, unsigned int n)\n{{\n\
         \x20   {name}_real acc[4] = {{0, 0, 0, 0}};\n    {name}_real tail = 0;\n    unsigned int t = 0u;\n\
         \x20   for (; t + 4u <= n; t += 4u) {{\n        acc[0] += a[t] * b[t];\n        acc[1] += a[t + 1u] * b[t + 1u];\n\
         \x20       acc[2] += a[t + 2u] * b[t + 2u];\n        acc[3] += a[t + 3u] * b[t + 3u];\n    }}\n\
         \x20   for (; t < n; ++t) {{\n        tail += a[t] * b[t];\n    }}\n\
         \x20   return (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail;\n}}\n"
    );
    if !(s.ring() && s.nv > 0) {
        return dot;
    }
    let np = s.taps * s.nr;
    dot + &format!(
        "\n/* sum w[t] window[t] over the window r(k-N) ... r(k-1), which starts at slot head of the\n\
         \x20  ring and wraps at its end; same partial sums as {name}_dot. */\n\
         static {name}_real {name}_window_dot(const {name}_real *w, const {name}_real *ring, unsigned int head)\n{{\n\
         \x20   {name}_real acc[4] = {{0, 0, 0, 0}};\n    {name}_real tail = 0;\n\
         \x20   const {name}_real *p = ring + head * {nr}u;\n    const {name}_real *end = ring + {np}u;\n    unsigned int t;\n\
         \x20   for (t = 0u; t < {full}u; ++t) {{\n        acc[t & 3u] += w[t] * *p;\n        if (++p == end) {{\n            p = ring;\n        }}\n    }}\n\
         \x20   for (; t < {np}u; ++t) {{\n        tail += w[t] * *p;\n        if (++p == end) {{\n            p = ring;\n        }}\n    }}\n\
         \x20   return (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail;\n}}\n",
        nr = s.nr,
        full = np - np % 4,
    )
}

fn step_body(name: &str, s: &Sizes, cols: usize, np: usize) -> String {
    let (nx, ny, nr, nv) = (s.nx, s.ny, s.nr, s.nv);
    let mut b = format!(
        "{}\n{{\n    {name}_real xz[{cols}];  /* [xi; y; r(k-N); r(k); v] */\n    {name}_real next[{}];  /* [xi(k+1); u(k)] */\n    unsigned int i;\n",
        step_signature(name, s),
        nx + s.nu,
    );
    let fill = |from: &str, at: usize, n: usize| {
        format!("    for (i = 0u; i < {n}u; ++i) {{\n        xz[{at}u + i] = {from};\n    }}\n")
    };
    for (unused, size) in [("y", ny), ("r_new", nr)] {
        if size == 0 {
            b += &format!("    (void){unused};\n");
        }
    }
    if nx > 0 {
        b += &fill("s->x[i]", 0, nx);
    }
    if ny > 0 {
        b += &fill("y[i]", nx, ny);
    }
    if nr > 0 {
        let old = if s.ring() { format!("s->ring[s->head * {nr}u + i]") } else { "r_new[i]".to_string() };
        b += &fill(&old, nx + ny, nr);
        b += &fill("r_new[i]", nx + ny + nr, nr);
    }
    if nv > 0 {
        // Without a ring buffer (N = 0) the FIR part has no taps: v = 0.
        let v =
            if s.ring() { format!("{name}_window_dot(&{name}_F[i * {np}u], s->ring, s->head)") } else { "0".into() };
        b += &fill(&v, nx + ny + 2 * nr, nv);
    }
    b += &format!(
        "    for (i = 0u; i < {}u; ++i) {{\n        next[i] = {name}_dot(&{name}_K[i * {cols}u], xz, {cols}u);\n    }}\n",
        nx + s.nu
    );
    if nx > 0 {
        b += &format!("    for (i = 0u; i < {nx}u; ++i) {{\n        s->x[i] = next[i];\n    }}\n");
    }
    b += &format!("    for (i = 0u; i < {}u; ++i) {{\n        u[i] = next[{nx}u + i];\n    }}\n", s.nu);
    if s.ring() {
        b += &format!(
            "    /* r(k) takes the slot of r(k-N), which becomes the newest; head moves to r(k-N+1). */\n\
             \x20   for (i = 0u; i < {nr}u; ++i) {{\n        s->ring[s->head * {nr}u + i] = r_new[i];\n    }}\n\
             \x20   s->head = (s->head + 1u) % {name}_N;\n"
        );
    }
    b + "}\n"
}
