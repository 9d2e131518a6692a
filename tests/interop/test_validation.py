"""Static checks of every packaged FMU by two independent FMI tools.

- `fmpy validate X.fmu` (FMPy 0.3.32, fmpy.validation.validate_fmu): the modelDescription.xml
  against the FMI XML schema, variable names against the structured-naming grammar, unique
  names, required start values, legal causality/variability/initial combinations, no start
  value with initial="calculated", units defined, ModelStructure (Outputs list every output,
  InitialUnknowns the expected set, dependencies/dependenciesKind lengths), no backslash in
  archive paths. Exit status = number of problems.
- `fmutool -input X.fmu -check` (fmu-manipulation-toolbox 2.0): the XSD schema of the FMI
  version, then the semantic rules of FMI 2.0.5 sections 2.2.7/2.2.8 (unique names,
  causality/variability/initial combinations, start values, ModelStructure references and
  dependencies). Any error makes it exit non-zero; the test also rejects ERROR lines.

Neither tool loads the binary; the simulation tests do.
"""

import pytest

from fmus import FMUS, fmu_path
from tools import error_lines, run_tool


@pytest.mark.parametrize("name", list(FMUS))
def test_fmpy_validate_reports_no_problem(name):
    status, log = run_tool("fmpy", "validate", fmu_path(name))
    assert status == 0, f"fmpy validate found problems:\n{log}"
    assert "No problems found." in log, log


@pytest.mark.parametrize("name", list(FMUS))
def test_fmutool_check_passes(name):
    status, log = run_tool("fmutool", "-input", fmu_path(name), "-check")
    assert status == 0, f"fmutool -check failed ({status}):\n{log}"
    errors = error_lines(log)
    assert not errors, "fmutool -check reported:\n" + "\n".join(errors)
    assert "seems to be compliant with FMI-2.0" in log, log
    assert "No semantic error against the FMI-2 standard." in log, log
