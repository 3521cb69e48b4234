// The noisy-preview block of the results (core/src/view/noisy.rs): for a design with
// "preview_noise": σ > 0 it states that the controller is the brute-force H2 one of the
// full augmented order, measuring [y; r(k) + σ·n(k)], and, once the view is drawn and
// the table has come from its worker (`noisyBenefit`), tabulates the benefit of preview
// J(0) − J(N) at the design's N for multiples of σ, with a bar for the share of J(0) it
// removes. Hidden for any other design.

/** The benefit table's caption for `view`, before its state. */
const benefitHeading = (view) => `The benefit of preview at N = ${view.preview} as the preview noise grows`;

/** Shows `view.noisyPreview` in `section` (hidden when the view has none); `fmt` formats numbers. */
export function showNoisy(section, view, fmt) {
  const noisy = view.noisyPreview;
  section.hidden = !noisy;
  if (!noisy) return;
  section.querySelector('#noisy-message').textContent = `σ = ${fmt(noisy.sigma)}: the controller measures`
    + ` [y; r(k) + σ·n(k)] and must estimate its delay line, so no low-order controller is known. This is the`
    + ` brute-force H₂ output-feedback design, a controller of order ${noisy.controllerOrder} (ng + N·lr + nr)`
    + ' with no shift register.';
  const table = section.querySelector('#noisy-benefit');
  table.hidden = !noisy.benefitShown;
  table.caption.textContent = `${benefitHeading(view)} (computing…)`;
  table.tBodies[0].replaceChildren();
}

/**
 * Fills the benefit table of `section` with `benefit` (a `noisyBenefit` result) for the
 * drawn `view`, or states `benefit`'s message when it is an Error.
 */
export function showBenefit(section, benefit, view, fmt) {
  const table = section.querySelector('#noisy-benefit');
  const heading = benefitHeading(view);
  if (benefit instanceof Error) {
    table.caption.textContent = `${heading}: not computed (${benefit.message})`;
    return;
  }
  table.caption.textContent = `${heading} (${benefit.ms.toFixed(0)} ms to compute)`;
  const largest = Math.max(...benefit.points.map((p) => p.percent), 1e-12);
  table.tBodies[0].replaceChildren(...benefit.points.map((p) => {
    const row = document.createElement('tr');
    row.classList.toggle('own', p.sigma === view.noisyPreview.sigma);
    const bar = document.createElement('span');
    bar.className = 'bar';
    bar.style.width = `${Math.max(0, (4 * p.percent) / largest).toFixed(2)}rem`;
    const share = document.createElement('td');
    share.append(bar, `${p.percent.toFixed(2)} %`);
    const cells = [p.sigma, p.zeroPreviewNorm, p.norm, p.benefit].map((x) => {
      const cell = document.createElement('td');
      cell.textContent = fmt(x);
      return cell;
    });
    row.append(...cells, share);
    return row;
  }));
}
