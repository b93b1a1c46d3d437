"""The contact-wire table's hardness basis (Table 7; docs/model.md, "Hardness basis")."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

import pcspark
from pcspark.cli import main
from pcspark.errors import ParameterError
from pcspark.materials import HARDNESS_BASES, wire_material, wire_materials

# Reference notes §1.4 (shared/reference/materials-and-grid.md): representative hard-drawn HV and
# H = 9.807·HV in MPa, as printed there (rounded to 1 MPa); Cu-ETP H110 temper ≥ 110 HV [src].
NOTES_HV_MPA = {
    "cu-etp": (110, 1079),
    "cuag0.1": (105, 1030),
    "cuag0.1-hs": (115, 1128),
    "cusn0.2": (120, 1177),
    "cusn0.4": (135, 1324),
    "cucd0.7": (125, 1226),
    "cumg0.2": (130, 1275),
    "cumg0.5": (150, 1471),
    "cuzr0.15": (115, 1128),
    "cucr1zr": (160, 1569),
}
PAPER_H_PA = 360e6  # seed paper §4.1: H = 360 MPa in every study


def test_default_basis_is_paper_scaled():
    assert HARDNESS_BASES == ("paper-scaled", "hard-drawn")


@pytest.mark.parametrize("name", sorted(NOTES_HV_MPA))
def test_hard_drawn_basis_is_the_notes_vickers_table(name):
    hv, mpa = NOTES_HV_MPA[name]
    m = wire_material(name, "hard-drawn")
    assert m.vickers_hv == hv and m.hardness_basis == "hard-drawn"
    assert m.hardness_pa / 1e6 == pytest.approx(mpa, abs=0.5)


@pytest.mark.parametrize("name", sorted(NOTES_HV_MPA))
def test_paper_scaled_basis_is_360_mpa_times_the_hardness_ratio_to_cu_etp(name):
    hv, mpa = NOTES_HV_MPA[name]
    m = wire_material(name)
    assert m.hardness_basis == "paper-scaled"
    # Two independent routes: the HV ratio, and the notes' MPa column ratio (rounding 1e-3).
    assert m.hardness_pa == pytest.approx(PAPER_H_PA * hv / 110, rel=1e-12)
    assert m.hardness_pa == pytest.approx(PAPER_H_PA * mpa / NOTES_HV_MPA["cu-etp"][1], rel=1e-3)


def test_materials_given_by_their_h_are_the_same_on_every_basis():
    for basis in HARDNESS_BASES:
        t = wire_materials(basis)
        given = t.filter(t["hardness_basis"] == "given")
        assert given["name"].to_list() == ["paper", "rig"]
        assert given["hardness_pa"].to_list() == [360e6, 359e6]
        assert given["vickers_hv"].null_count() == 2


def test_spark_rate_takes_the_basis_and_harder_spots_spark_more():
    force = 110.0 + 60.0 * np.sin(np.arange(5000) * 0.013)
    current = np.full(force.size, 300.0)
    scaled = pcspark.spark_rate(force, current, material="cumg0.5")
    hard = pcspark.spark_rate(force, current, material="cumg0.5", hardness_basis="hard-drawn")
    assert scaled.parameters["hardness_basis"] == "paper-scaled"
    assert hard.parameters["hardness_pa"] / scaled.parameters["hardness_pa"] == pytest.approx(9.807 * 110 / 360)
    assert hard.expected_eta > scaled.expected_eta
    # The paper's own material ignores the basis: bit-identical results.
    a = pcspark.spark_rate(force, current, material="paper", repetitions=2, seed=3)
    b = pcspark.spark_rate(force, current, material="paper", repetitions=2, seed=3, hardness_basis="hard-drawn")
    assert np.array_equal(a.sparks, b.sparks)


def test_unknown_basis_is_a_parameter_error_naming_it():
    with pytest.raises(ParameterError, match=r"hardness basis 'annealed'.*paper-scaled, hard-drawn"):
        pcspark.spark_rate([100.0], [10.0], material="cumg0.5", hardness_basis="annealed")
    user = pcspark.WireMaterial("mine", hardness_pa=360e6, resistivity_ohm_m=2.39e-8)
    with pytest.raises(ParameterError, match=r"hardness_basis = 'annealed'"):
        pcspark.spark_rate([100.0], [10.0], material=user, hardness_basis="annealed")


def test_cli_materials_shows_the_basis():
    out = CliRunner().invoke(main, ["materials", "--hardness-basis", "hard-drawn", "--json"])
    assert out.exit_code == 0, out.output
    rows = {r["name"]: r for r in json.loads(out.output)["wires"]}
    assert rows["cumg0.5"]["hardness_basis"] == "hard-drawn" and rows["cumg0.5"]["vickers_hv"] == 150
    text = CliRunner().invoke(main, ["materials"]).output
    assert "paper-scaled basis" in text and "490.9" in text


def test_table7_is_the_nine_alloys_of_five_families():
    from pcspark.study import table7_materials

    names = table7_materials()
    assert len(names) == 9 and "cu-etp" not in names
    families = wire_materials().filter(wire_materials()["name"].is_in(names))["family"].to_list()
    assert set(families) == {"Cu-Ag", "Cu-Sn", "Cu-Cd", "Cu-Mg", "Cu-Zr", "Cu-Cr-Zr"}  # Zr: two alloys
