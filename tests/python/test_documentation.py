"""The documentation inside each packaged FMU, read by tools we did not write: html5lib (the
WHATWG HTML5 parsing algorithm) in strict mode finds no parse error in
documentation/index.html, the page lists exactly the variables FMPy reads from the
modelDescription.xml, FMPy sees the license and copyright, and the page's FMPy example runs as
printed."""

import ast
import shutil
import subprocess
import sys
import zipfile

import html5lib
import pytest
from fmpy import read_model_description

from fmu_helpers import FMU_NAMES, fmu_file


def parsed_page(name):
    with zipfile.ZipFile(fmu_file(name)) as fmu:
        html = fmu.read("documentation/index.html")
    parser = html5lib.HTMLParser(strict=True, namespaceHTMLElements=False)
    # strict: the first parse error (a stray end tag, a bad character reference, a missing
    # doctype, ...) raises html5lib.html5parser.ParseError.
    return parser.parse(html, transport_encoding="utf-8")


@pytest.mark.parametrize("name", FMU_NAMES)
def test_the_page_is_valid_html5_and_lists_every_variable(name):
    page = parsed_page(name)
    assert page.find("head/title").text.startswith(name)
    listed = [
        row.find("td/code").text
        for table in page.iter("table") if table.get("class") == "variables"
        for row in table.iter("tr") if row.find("td") is not None
    ]
    md = read_model_description(fmu_file(name))
    assert sorted(listed) == sorted(v.name for v in md.modelVariables)
    assert md.license == "MIT OR Apache-2.0"
    assert md.copyright and "ACTCCS" in md.copyright


@pytest.mark.parametrize("name", FMU_NAMES)
def test_the_pages_fmpy_example_runs(name, tmp_path):
    code = parsed_page(name).find(".//pre/code").text
    assert f'"{name}.fmu"' in code
    shutil.copy(fmu_file(name), tmp_path)
    run = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    names_line, last_row = run.stdout.strip().splitlines()[-2:]
    outputs = [v.name for v in read_model_description(fmu_file(name)).modelVariables
               if v.causality == "output"]
    recorded = ast.literal_eval(names_line)
    # FMPy groups the recorded variables by type: compare as sets.
    assert recorded[0] == "time" and sorted(recorded[1:]) == sorted(outputs)
    # The last row is the stop time, 1 s.
    assert float(last_row.strip("(").split(",")[0]) == pytest.approx(1.0), last_row
