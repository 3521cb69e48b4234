//! The controller as one GNU Octave / MATLAB function file, `NAME.m`: the zero state,
//! the step, the matrices, and the controller as `ss` objects with its sample time. Only
//! `NAME('ss')` needs a toolbox (Octave's control package, which it loads).

use super::text::{fill, prefixed, wrapped};
use super::{File, Runnable};
use crate::linalg::Matrix;
use crate::linalg::row_major;

const TEMPLATE: &str = r#"%
% Use:
%   s = @NAME@('init');                  the zero state (a struct; 'reset' is the same)
%   [u, s] = @NAME@('step', s, y, r_new); one sample: u(k) from y(k) and r_new = r(k)
%   c = @NAME@('data');                  K, F, the sizes and Ts
%   [kbar, full] = @NAME@('matrices');   the realisations as structs of A, B, C, D:
%       kbar: inputs [y; r(k-N); ...; r(k)], state xi (the thesis' K-bar);
%       full: inputs [y; r(k)], state [xi; r(k-N); ...; r(k-1)], the map of 'step'
%   [kbar, full] = @NAME@('ss');         the same as ss objects with Ts (Octave: the
%                                        control package, pkg install -forge control)
function varargout = @NAME@(command, varargin)
  if nargin < 1
    command = 'data';
  end
  c = controller_data();
  switch command
    case 'data'
      varargout{1} = c;
    case {'init', 'reset'}
      varargout{1} = struct('x', zeros(c.NX, 1), 'ring', zeros(c.NR, c.N), 'head', 0);
    case 'step'
      [varargout{1}, varargout{2}] = controller_step(c, varargin{:});
    case 'matrices'
      [varargout{1}, varargout{2}] = controller_matrices(c);
    case 'ss'
      if exist('OCTAVE_VERSION', 'builtin')
        pkg load control;
      end
      [kbar, full] = controller_matrices(c);
      varargout{1} = ss(kbar.A, kbar.B, kbar.C, kbar.D, c.Ts);
      varargout{2} = ss(full.A, full.B, full.C, full.D, c.Ts);
    otherwise
      error('%s: unknown command "%s"; use init, reset, step, data, matrices or ss', mfilename, command);
  end
end

function c = controller_data()
  persistent cached
  if isempty(cached)
    % K = [A B; C D] on [xi; y; r(k-N); r(k); v] -> [xi(k+1); u(k)]
    K = @K@;
    % F: v = F [r(k-N); ...; r(k-1)]
    F = @F@;
    cached = struct('NY', @NY@, 'NR', @NR@, 'NU', @NU@, 'NX', @NX@, 'N', @N@, 'NV', @NV@, 'Ts', @TS@, 'K', K, 'F', F);
  end
  c = cached;
end

function [u, s] = controller_step(c, s, y, r_new)
  y = y(:);
  r_new = r_new(:);
  if numel(y) ~= c.NY || numel(r_new) ~= c.NR
    error('%s: step needs y with %d values and r_new with %d values (got %d and %d)', mfilename, c.NY, c.NR, numel(y), numel(r_new));
  end
  if c.N > 0
    order = [s.head + 1:c.N, 1:s.head];
    window = reshape(s.ring(:, order), [], 1);
    r_old = s.ring(:, s.head + 1);
  else
    window = zeros(0, 1);
    r_old = r_new;
  end
  xz = [s.x; y; r_old; r_new; c.F * window];
  nxt = c.K * xz;
  s.x = nxt(1:c.NX, 1);
  u = nxt(c.NX + 1:end, 1);
  if c.N > 0
    s.ring(:, s.head + 1) = r_new;
    s.head = mod(s.head + 1, c.N);
  end
end

function [kbar, full] = controller_matrices(c)
  nx = c.NX;
  a = c.K(1:nx, 1:nx);
  b = c.K(1:nx, nx + 1:end);
  cc = c.K(nx + 1:end, 1:nx);
  d = c.K(nx + 1:end, nx + 1:end);
  [by, bw, bn] = controller_taps(c, b);
  [dy, dw, dn] = controller_taps(c, d);
  kbar = struct('A', a, 'B', [by, bw, bn], 'C', cc, 'D', [dy, dw, dn]);
  np = c.N * c.NR;
  shift = diag(ones(max(np - c.NR, 0), 1), c.NR);
  shift = shift(1:np, 1:np);
  enter = [zeros(np - c.NR * (np > 0), c.NR); eye(c.NR * (np > 0), c.NR)];
  full = struct('A', [a, bw; zeros(np, nx), shift], 'B', [by, bn; zeros(np, c.NY), enter], ...
                'C', [cc, dw], 'D', [dy, dn]);
end

function [my, window, mn] = controller_taps(c, m)
  % The columns of m acting on y, on r(k-N) ... r(k-1), and on r(k).
  my = m(:, 1:c.NY);
  m_old = m(:, c.NY + 1:c.NY + c.NR);
  mn = m(:, c.NY + c.NR + 1:c.NY + 2 * c.NR);
  if c.N > 0
    window = m(:, c.NY + 2 * c.NR + 1:end) * c.F;
    window(:, 1:c.NR) = window(:, 1:c.NR) + m_old;
  else
    window = zeros(size(m, 1), 0);
    mn = mn + m_old;
  end
end
"#;

/// A matrix literal: `reshape([...], cols, rows).'` from the row-major entries.
fn literal(m: &Matrix) -> String {
    if m.nrows() * m.ncols() == 0 {
        return format!("zeros({}, {})", m.nrows(), m.ncols());
    }
    format!(
        "reshape([ ...\n{} ...\n      ], {}, {}).'",
        wrapped(&row_major(m), 4, "      ", ", ...\n"),
        m.ncols(),
        m.nrows()
    )
}

/// `NAME.m`.
pub fn generate(r: &Runnable, name: &str) -> File {
    let extra = [("@NAME@", name.to_string()), ("@K@", literal(&r.k_matrix())), ("@F@", literal(&r.controller.fir))];
    let body = fill(TEMPLATE, r, &extra);
    File { name: format!("{name}.m"), contents: format!("{}\n{body}", prefixed(&r.description(name), "% ")) }
}
