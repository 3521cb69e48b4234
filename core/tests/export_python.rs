//! The exported Python module, run by the project's Python with numpy (.venv, made by
//! scripts/setup.sh), on the test vectors of every design that synthesises: `Controller`
//! reproduces the Rust controller's u, `reset()` returns it to rest, the `full`
//! realisation of `state_space()` simulated by numpy gives the same u, and so does
//! `ss()["full"]`, a python-control system with dt = Ts, simulated by python-control's
//! `forced_response`.

mod support;

use preview_core::export::Language;
use std::process::Command;
use support::export::*;

/// Plays the vectors through Controller.step, then (after "---") through the `full`
/// realisation, then (after another "---") through python-control's response of `ss()`;
/// checks reset() and the sample time on the way.
const DRIVER: &str = r##"
import importlib, sys
import numpy as np

folder, name = sys.argv[1], sys.argv[2]
sys.path.insert(0, folder)
mod = importlib.import_module(name)
data = np.loadtxt(f"{folder}/{name}_vectors.txt", comments="#", ndmin=2)
ny, nr = mod.NY, mod.NR
c = mod.Controller()
first = [c.step(row[:ny], row[ny:ny + nr]) for row in data]
c.reset()
again = [c.step(row[:ny], row[ny:ny + nr]) for row in data[:50]]
assert all(np.array_equal(a, b) for a, b in zip(first, again)), "reset() does not return to rest"
for u in first:
    print(" ".join(repr(float(x)) for x in u))
print("---")
a, b, cc, d = mod.state_space()["full"]
x = np.zeros(a.shape[0])
for row in data:
    v = row[:ny + nr]
    print(" ".join(repr(float(t)) for t in cc @ x + d @ v))
    x = a @ x + b @ v
print("---")
import control
system = mod.ss()["full"]
assert system.dt == mod.TS, f"ss() has dt = {system.dt}, not Ts = {mod.TS}"
steps = np.arange(len(data)) * mod.TS
response = control.forced_response(system, T=steps, U=data[:, :ny + nr].T)
for u in np.atleast_2d(response.outputs).T:
    print(" ".join(repr(float(t)) for t in u))
"##;

#[test]
fn python_module_reproduces_the_rust_controller() {
    let python = python();
    let scratch_root = scratch("python-driver");
    let driver = scratch_root.join("driver.py");
    std::fs::write(&driver, DRIVER).unwrap();
    let mut report = Vec::new();
    for (case, runnable) in cases() {
        let name = &case.label;
        let dir = export_to(&runnable, Language::Python, name, &format!("python/{name}"));
        let inputs = runnable.controller.measurements + runnable.controller.previewed;
        let v = read_vectors(&dir.join(format!("{name}_vectors.txt")), inputs);
        let out = run(Command::new(&python).arg(&driver).arg(&dir).arg(name), SETUP);
        let runs: Vec<&str> = out.split("---\n").collect();
        let [step, full, ss] = runs[..] else { panic!("{name}: expected three runs, got {}", runs.len()) };
        let error = |run: &str| relative_error(&v.u, &parse_rows(run));
        let (e_step, e_full, e_ss) = (error(step), error(full), error(ss));
        report.push(format!("{name}: step {e_step:.1e}, state_space full {e_full:.1e}, ss full {e_ss:.1e}"));
        assert!(e_step <= 1e-10, "{name}: Controller.step is {e_step:e} from the Rust controller");
        assert!(e_full <= 1e-8, "{name}: state_space()['full'] is {e_full:e} from the Rust controller");
        assert!(e_ss <= 1e-8, "{name}: ss()['full'] simulated by python-control is {e_ss:e} from the Rust controller");
    }
    eprintln!("{}", report.join("\n"));
}
