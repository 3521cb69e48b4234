//! Diagonal state scaling of a system `[A, B; C, ·]` by powers of two (Osborne sweeps, as
//! in the state-space balancing of control toolboxes): x = D·x̃ with `D⁻¹AD`, `D⁻¹B`,
//! `CD` whose rows and columns have comparable 1-norms, state by state and block by
//! block (the strongly connected blocks of A's graph). Powers of two make scaling and
//! unscaling exact; eigenvalues, transfer functions and ranks do not change, but rank
//! and residual tests on the scaled data become meaningful for plants whose states have
//! very different sizes.

use super::Matrix;

/// Sweeps at most, per pass.
const MAX_SWEEPS: usize = 40;
/// Passes of block balancing at most.
const MAX_BLOCK_PASSES: usize = 4;
/// Largest |log₂ dᵢ|.
const MAX_LOG2_SCALE: i32 = 300;

/// The diagonal of D balancing `[a, inputs…; outputs…, 0]`: Osborne sweeps over the
/// states, then over the strongly connected blocks of a's graph, in turn.
///
/// The block step scales all the states of one block by a common factor, trading the
/// entries that enter the block from outside (other blocks and the inputs) against
/// those that leave it (to other blocks and the outputs). Inside a block it changes
/// nothing, so per-state sweeps, dominated by a block's own entries, do not see it. It
/// is what separates a companion-form plant (B = e₁, C ~ 1e-8: one block, x = s·x′
/// trading B/s against C·s) from a balanced one, and a plant from the weights that read
/// it.
pub fn osborne(a: &Matrix, inputs: &[&Matrix], outputs: &[&Matrix]) -> Vec<f64> {
    let n = a.nrows();
    let input_norms: Vec<f64> =
        (0..n).map(|i| inputs.iter().map(|b| (0..b.ncols()).map(|c| b[(i, c)].abs()).sum::<f64>()).sum()).collect();
    let output_norms: Vec<f64> =
        (0..n).map(|i| outputs.iter().map(|c| (0..c.nrows()).map(|r| c[(r, i)].abs()).sum::<f64>()).sum()).collect();
    let blocks = strongly_connected_blocks(a);
    let mut d = vec![1.0; n];
    for _ in 0..MAX_BLOCK_PASSES {
        sweeps(a, &input_norms, &output_norms, &mut d);
        let mut changed = false;
        for block in &blocks {
            let (into, out_of) = block_flows(a, &input_norms, &output_norms, &d, block);
            changed |= rescale(&mut d, block, into, out_of);
        }
        if !changed {
            break;
        }
    }
    d
}

/// Per-state Osborne sweeps on `d`.
fn sweeps(a: &Matrix, input_norms: &[f64], output_norms: &[f64], d: &mut [f64]) {
    let n = a.nrows();
    for _ in 0..MAX_SWEEPS {
        let mut changed = false;
        for i in 0..n {
            // Column i of [A; C] grows with dᵢ, row i of [A, B] shrinks (off the diagonal).
            let column = (0..n).filter(|&r| r != i).map(|r| (a[(r, i)] * d[i] / d[r]).abs()).sum::<f64>()
                + output_norms[i] * d[i];
            let row = (0..n).filter(|&c| c != i).map(|c| (a[(i, c)] * d[c] / d[i]).abs()).sum::<f64>()
                + input_norms[i] / d[i];
            changed |= rescale(d, &[i], row, column);
        }
        if !changed {
            break;
        }
    }
}

/// The 1-norms of the entries entering `block` (rows of [A, B] in the block, columns
/// outside it) and leaving it (columns of [A; C] in the block, rows outside it).
fn block_flows(a: &Matrix, input_norms: &[f64], output_norms: &[f64], d: &[f64], block: &[usize]) -> (f64, f64) {
    let n = a.nrows();
    let inside = |k: usize| block.contains(&k);
    let mut into = 0.0;
    let mut out_of = 0.0;
    for &i in block {
        into += (0..n).filter(|&c| !inside(c)).map(|c| (a[(i, c)] * d[c] / d[i]).abs()).sum::<f64>()
            + input_norms[i] / d[i];
        out_of += (0..n).filter(|&r| !inside(r)).map(|r| (a[(r, i)] * d[i] / d[r]).abs()).sum::<f64>()
            + output_norms[i] * d[i];
    }
    (into, out_of)
}

/// Multiplies dᵢ, i in `states`, by the power of two f that brings `shrinking / f` and
/// `growing · f` within a factor 4 of each other (within the scale limits); whether it
/// changed anything.
fn rescale(d: &mut [f64], states: &[usize], shrinking: f64, growing: f64) -> bool {
    if !(shrinking > 0.0 && growing > 0.0 && shrinking.is_finite() && growing.is_finite()) {
        return false;
    }
    let exponent = |x: f64| x.log2() as i32;
    let (lo, hi) = states.iter().fold((0, 0), |(lo, hi), &i| (lo.min(exponent(d[i])), hi.max(exponent(d[i]))));
    let k = ((0.5 * (shrinking / growing).log2()).round() as i32).clamp(-MAX_LOG2_SCALE - lo, MAX_LOG2_SCALE - hi);
    if k == 0 {
        return false;
    }
    let f = 2f64.powi(k);
    states.iter().for_each(|&i| d[i] *= f);
    true
}

/// The strongly connected components of the graph of `a` (an edge j → i for each
/// a_ij ≠ 0, i ≠ j), by Tarjan's algorithm with an explicit stack (orders in the
/// thousands must not exhaust the call stack, e.g. in WebAssembly).
fn strongly_connected_blocks(a: &Matrix) -> Vec<Vec<usize>> {
    let n = a.nrows();
    let successors = |v: usize, from: usize| (from..n).find(|&w| w != v && a[(w, v)] != 0.0);
    let (mut index, mut low) = (vec![usize::MAX; n], vec![0; n]);
    let (mut on_stack, mut stack, mut blocks) = (vec![false; n], Vec::new(), Vec::new());
    let mut next = 0;
    for root in 0..n {
        if index[root] != usize::MAX {
            continue;
        }
        // (vertex, the first successor not yet looked at)
        let mut path = vec![(root, 0)];
        index[root] = next;
        low[root] = next;
        next += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&mut (v, ref mut from)) = path.last_mut() {
            if let Some(w) = successors(v, *from) {
                *from = w + 1;
                if index[w] == usize::MAX {
                    index[w] = next;
                    low[w] = next;
                    next += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    path.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            path.pop();
            if let Some(&(parent, _)) = path.last() {
                low[parent] = low[parent].min(low[v]);
            }
            if low[v] == index[v] {
                let mut block = Vec::new();
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    block.push(w);
                    if w == v {
                        break;
                    }
                }
                blocks.push(block);
            }
        }
    }
    blocks
}

/// `D⁻¹·M`: the rows of `m` (a matrix acting into the state) in the scaled coordinates.
pub fn scale_rows(m: &Matrix, d: &[f64]) -> Matrix {
    Matrix::from_fn(m.nrows(), m.ncols(), |r, c| m[(r, c)] / d[r])
}

/// `M·D`: the columns of `m` (a matrix reading the state) in the scaled coordinates.
pub fn scale_columns(m: &Matrix, d: &[f64]) -> Matrix {
    Matrix::from_fn(m.nrows(), m.ncols(), |r, c| m[(r, c)] * d[c])
}

/// `D·M̃`: the rows of `m` (a matrix acting into the scaled state) back in the original
/// coordinates; the inverse of [`scale_rows`].
pub fn unscale_rows(m: &Matrix, d: &[f64]) -> Matrix {
    Matrix::from_fn(m.nrows(), m.ncols(), |r, c| m[(r, c)] * d[r])
}

/// `M̃·D⁻¹`: the columns of `m` (a matrix reading the scaled state) back in the original
/// coordinates; the inverse of [`scale_columns`].
pub fn unscale_columns(m: &Matrix, d: &[f64]) -> Matrix {
    Matrix::from_fn(m.nrows(), m.ncols(), |r, c| m[(r, c)] / d[c])
}

/// `D⁻¹·X·D⁻¹`: a quadratic form of x̃ (a cost x̃'X̃x̃) as one of x, or a covariance of x
/// as one of x̃.
pub fn congruence_down(x: &Matrix, d: &[f64]) -> Matrix {
    Matrix::from_fn(x.nrows(), x.ncols(), |i, j| x[(i, j)] / (d[i] * d[j]))
}

/// `D·X·D`: a quadratic form of x as one of x̃, or a covariance of x̃ as one of x; the
/// inverse of [`congruence_down`].
pub fn congruence_up(x: &Matrix, d: &[f64]) -> Matrix {
    Matrix::from_fn(x.nrows(), x.ncols(), |i, j| x[(i, j)] * d[i] * d[j])
}

#[cfg(test)]
mod block_tests {
    use super::*;
    use crate::linalg::from_row_slice;

    #[test]
    fn blocks_of_a_companion_plant_feeding_an_integrator() {
        // States 0–2: a companion block (0 → 1 → 2 → 0); state 3 reads state 0.
        let a =
            from_row_slice(4, 4, &[3.0, -3.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1e-8, 0.0, 0.0, 1.0]);
        let mut blocks = strongly_connected_blocks(&a);
        blocks.iter_mut().for_each(|b| b.sort());
        blocks.sort();
        assert_eq!(blocks, vec![vec![0, 1, 2], vec![3]]);
    }

    /// x = s·x′ on a companion form (B = e₁, C ~ 1e-8) leaves A alone, so only the block
    /// step can undo it: D⁻¹B and CD end within a factor 4 of each other.
    #[test]
    fn a_companion_form_gets_a_common_factor_that_balances_b_against_c() {
        let a = from_row_slice(3, 3, &[2.9979, -2.9959, 0.998, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
        let b = from_row_slice(3, 1, &[1.0, 0.0, 0.0]);
        let c = from_row_slice(1, 3, &[-7.6e-8, -5.2e-11, -2.5e-8]);
        let d = osborne(&a, &[&b], &[&c]);
        let (bs, cs) = (scale_rows(&b, &d).norm_l1(), scale_columns(&c, &d).norm_l1());
        assert!(bs / cs < 4.0 && cs / bs < 4.0, "‖D⁻¹B‖ = {bs}, ‖CD‖ = {cs}, D = {d:?}");
        assert!(d.iter().all(|x| x.log2().fract() == 0.0), "{d:?}");
    }

    #[test]
    fn a_long_cycle_is_one_block() {
        let n = 2000;
        let a = Matrix::from_fn(n, n, |i, j| if i == j + 1 || (i == 0 && j == n - 1) { 1.0 } else { 0.0 });
        assert_eq!(strongly_connected_blocks(&a).len(), 1);
    }
}
