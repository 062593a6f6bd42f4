"""ecos (ecospy 0.7.2) as a fourth importer, beside FMPy, libcosim and our master: it runs the
SSP that `actccs export-ssp` writes for each standard scenario, with ecos's own SSP reader,
parameter bindings and fixed-step algorithm, through tools/bench/ecos_run.py (the runner the
bench times), and every output of every instance at t = 2 s equals that of
`actccs run --algorithm jacobi` at the same 1 ms step bit for bit.

Why bit for bit, and what it took (docs/fmi.md, "ecos"): ecos steps like our Jacobi master
(every instance with the outputs of the previous communication point), and its initialization
reaches the same values here. Its one difference was the parameter bindings: ecos treats every
ssv:ParameterSet as a named alternative and applies only the one `init()` names — none by
default. Our SSD named each component's set after the component, so ecos ran the FMUs' defaults:
in active_v20 `trolleybus.suspension` stayed true, the body moved under the pantograph's base
force, and F_contact at t = 2 s was 83.4826559 N instead of 83.4826540 N. The exporter now names
every set after the scenario and the runner passes that name to `init()`.
"""

import json
import subprocess
import sys
import zipfile

import pytest
from fmpy import read_model_description

from fmu_helpers import FMU_DIR, REPO_ROOT

sys.path.insert(0, str(REPO_ROOT / "tools" / "bench"))
import ecos_run  # noqa: E402 (loads libtbb.so.12 from the venv, then ecospy)

SCENARIOS = ("active_v20", "passive_v20", "vehicle_bumps_v14")
STOP = 2.0
STEP_NS = 1_000_000


def actccs(actccs_bin, *args):
    done = subprocess.run([str(actccs_bin), *map(str, args)], cwd=REPO_ROOT,
                          capture_output=True, text=True)
    assert done.returncode == 0, f"actccs {' '.join(map(str, args))}:\n{done.stderr}"


def outputs_of(scenario_file):
    """Every output of every instance of a scenario, `instance.variable`."""
    import tomllib

    with open(scenario_file, "rb") as f:
        instances = tomllib.load(f)["instances"]
    names = []
    for inst, spec in instances.items():
        md = read_model_description(str(FMU_DIR / f"{spec['fmu']}.fmu"))
        names += [f"{inst}.{v.name}" for v in md.modelVariables if v.causality == "output"]
    return names


def last_row(csv_path):
    import csv

    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    return rows[-1]


@pytest.mark.parametrize("name", SCENARIOS)
def test_ecos_equals_ours_bit_for_bit(name, actccs_bin, fmu_paths, tmp_path):
    toml = REPO_ROOT / "examples" / f"{name}.toml"
    outputs = outputs_of(toml)
    ssp = tmp_path / f"{name}.ssp"
    actccs(actccs_bin, "export-ssp", toml, ssp, "--set", f"stop_time={STOP}")
    out = tmp_path / "ours"
    actccs(actccs_bin, "run", toml, "--algorithm", "jacobi", "--set", f"stop_time={STOP}",
           "--set", "stats_from=0", "--set", f"output_interval={STOP}",
           "--set", "outputs=" + json.dumps(outputs), "--out", out, "--no-plots", "--quiet")
    ours = last_row(out / "results.csv")
    assert float(ours["time"]) == STOP
    _, _, final = ecos_run.run(ssp, STOP, STEP_NS, outputs)
    differ = []
    for n in outputs:
        a, b = float(final[n]), float(ours[n])
        if a != b:
            differ.append(f"{n}: ecos {a!r}, ours {b!r}")
    assert not differ, f"{name} at t = {STOP} s:\n" + "\n".join(differ)


def test_ecos_applies_every_parameter_binding(actccs_bin, fmu_paths, tmp_path):
    """A Real, an Integer and a Boolean parameter that differ from the FMUs' defaults reach the
    instances (read back from ecos after init)."""
    ssp = tmp_path / "set.ssp"
    actccs(actccs_bin, "export-ssp", REPO_ROOT / "examples" / "active_v20.toml", ssp,
           "--set", "controller.F_ref=100", "--set", "catenary.contact_model=0")
    assert ecos_run.parameter_set(ssp) == "active_v20"
    sim = ecos_run.EcosSimulation(ssp_path=str(ssp), step_size=STEP_NS * 1e-9)
    try:
        assert sim.init(parameter_set=ecos_run.parameter_set(ssp))
        assert sim.get_real("controller::F_ref") == 100.0
        assert sim.get_integer("catenary::contact_model") == 0
        assert sim.get_bool("trolleybus::suspension") is False
    finally:
        sim.free()


def test_parameter_sets_of_several_names_are_refused(actccs_bin, fmu_paths, tmp_path):
    """An SSP whose sets carry different names (as ours did) cannot be run with all its
    parameters in ecos: the runner says so instead of running the defaults."""
    ssp = tmp_path / "one.ssp"
    actccs(actccs_bin, "export-ssp", REPO_ROOT / "examples" / "active_v20.toml", ssp)
    renamed = tmp_path / "renamed.ssp"
    with zipfile.ZipFile(ssp) as src, zipfile.ZipFile(renamed, "w") as dst:
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename == "SystemStructure.ssd":
                text = data.decode()
                first = text.index('name="active_v20"', text.index("ssv:ParameterSet"))
                data = (text[:first] + 'name="catenary"' + text[first + len('name="active_v20"'):]).encode()
            dst.writestr(item, data)
    with pytest.raises(SystemExit, match="parameter sets named"):
        ecos_run.parameter_set(renamed)
