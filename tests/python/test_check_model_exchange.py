"""`actccs check`'s description verdicts on Model Exchange FMUs agree with FMPy 0.3.32's
validate_fmu: the four C models of tests/fixtures/me (built here) are clean for both, and each
broken variant FMPy's validator knows (a Derivatives entry naming a variable without a
derivative attribute, numberOfEventIndicators that is no unsigned integer, a continuous
Integer) fails both. FMPy does not check that a state is a continuous Real that is not a
parameter (me.md.states): that variant is ours alone and is asserted as such, so that a
future FMPy that checks it shows up here."""

import json
import os
import subprocess
import zipfile

import pytest
from fmpy.validation import validate_fmu

from fmu_helpers import REPO_ROOT

FIXTURES = REPO_ROOT / "tests" / "fixtures" / "me"
MODELS = ("BouncingBall", "Dahlquist", "Stair", "VanDerPol")


@pytest.fixture(scope="module")
def libraries(tmp_path_factory):
    """{model identifier: .so} of the four C models, compiled with the system's cc."""
    out = tmp_path_factory.mktemp("me_check_so")
    so = {}
    for ident in MODELS:
        so[ident] = out / f"{ident}.so"
        subprocess.run([os.environ.get("CC", "cc"), "-shared", "-fPIC", "-O0", "-o",
                        str(so[ident]), str(FIXTURES / f"{ident}.c")], check=True)
    return so


def package(tmp_path, libraries, ident, xml):
    fmu = tmp_path / f"{ident}.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", xml)
        z.write(libraries[ident], f"binaries/linux64/{ident}.so")
    return fmu


def actccs_check(actccs_bin, fmu, tmp_path):
    r = subprocess.run([str(actccs_bin), "check", "--json", "--report", str(tmp_path / "r.md"),
                        str(fmu)], capture_output=True, text=True, timeout=300)
    assert r.returncode in (0, 1), r.stderr
    (report,) = json.loads(r.stdout)
    return {f["id"]: f for f in report["findings"]}


def description_failures(findings):
    """The failed description rules (md.* and me.md.*)."""
    return sorted(i for i, f in findings.items()
                  if f["outcome"] == "fail" and (i.startswith("md.") or i.startswith("me.md.")))


def original(ident):
    return (FIXTURES / f"{ident}.xml").read_text()


@pytest.mark.parametrize("ident", MODELS)
def test_the_fixtures_are_clean_for_both(actccs_bin, libraries, tmp_path, ident):
    fmu = package(tmp_path, libraries, ident, original(ident))
    assert validate_fmu(str(fmu)) == []
    findings = actccs_check(actccs_bin, fmu, tmp_path)
    assert description_failures(findings) == []
    assert findings["me.md.states"]["outcome"] == "pass"


BROKEN = {
    # (model, replaced, replacement): the rule of ours that fails, FMPy's words.
    "derivatives-entry-without-derivative": (
        "Dahlquist", '<Derivatives><Unknown index="2"/>', '<Derivatives><Unknown index="1"/>',
        "md.derivatives", 'must have the attribute "derivative"'),
    "negative-event-indicators": (
        "BouncingBall", 'numberOfEventIndicators="1"', 'numberOfEventIndicators="-1"',
        "me.md.event-indicators", "numberOfEventIndicators"),
    "continuous-integer": (
        "Dahlquist", '<ScalarVariable name="k" valueReference="2" causality="parameter" '
        'variability="fixed" initial="exact"><Real start="1"/>',
        '<ScalarVariable name="k" valueReference="2" causality="local" '
        'variability="continuous" initial="exact"><Integer start="1"/>',
        "md.variability-type", 'must have variability != "continuous"'),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_a_broken_description_fails_both(actccs_bin, libraries, tmp_path, case):
    ident, old, new, rule, fmpy_words = BROKEN[case]
    xml = original(ident)
    assert old in xml
    fmu = package(tmp_path, libraries, ident, xml.replace(old, new))
    problems = validate_fmu(str(fmu))
    assert any(fmpy_words in p for p in problems), problems
    findings = actccs_check(actccs_bin, fmu, tmp_path)
    assert rule in description_failures(findings), findings.get(rule)


def test_a_parameter_as_state_fails_ours_only(actccs_bin, libraries, tmp_path):
    """der(x) declared the derivative of the fixed parameter k: FMPy 0.3.32 accepts it."""
    xml = original("Dahlquist").replace('derivative="1"', 'derivative="3"')
    fmu = package(tmp_path, libraries, "Dahlquist", xml)
    assert validate_fmu(str(fmu)) == []
    findings = actccs_check(actccs_bin, fmu, tmp_path)
    assert description_failures(findings) == ["me.md.states"], findings["me.md.states"]
