"""BreakageModel: a host's view of the model (SPEC §3–11), its arrays and its errors."""

import math
import os
import pathlib

import numpy as np
import pytest

import dembreak
from conftest import MATERIALS


def particles(model, material, n, d=0.02, v=(0.0, 0.0, -1.0)):
    m = material.density * math.pi / 6 * d**3
    pos = np.column_stack([np.arange(n) * 0.1, np.zeros(n), np.zeros(n)])
    return model.add_particles(np.full(n, d), np.full(n, m), pos, np.array(v)), m


def test_ef_from_the_same_streams_as_cpp(copper):
    model = dembreak.BreakageModel([copper], {"seed": 17})
    ids, _ = particles(model, copper, 50)
    ef = model.particles()["fracture_energy"]
    assert np.array_equal(ef, dembreak.sample(copper, 0.02, 17, ids + 1, 0))


def test_breakage_returns_removals_and_fragments(copper):
    model = dembreak.BreakageModel([copper], {"seed": 5, "family_rule": "weighted",
                                              "keep_surplus": True})
    ids, m = particles(model, copper, 40)
    # Hits far above every Ef (4·E50 is the truncation): all break.
    model.contact_begin(ids, -1)
    model.contact_end(ids, -1, 5 * 4 * dembreak.e50(copper, 0.02) * m, 0.0)
    assert model.pending == 40
    out = model.apply()
    assert sorted(out["removed"]) == list(ids)
    f = out["fragments"]
    assert set(f["parent"]) == set(ids)
    assert np.all(f["diameter"] < 0.02) and np.all(f["material"] == 0)
    # Fragment j of a parent has uid derive_uid(parent uid, j) (random.hpp).
    first = f["parent"] == ids[0]
    assert np.array_equal(f["uid"][first], dembreak.derive_uid(ids[0] + 1, np.arange(first.sum())))
    assert np.array_equal(f["parent_uid"], f["parent"] + 1)
    # Each fragment moves with its parent (ω = 0) and lies inside it (SPEC §9).
    assert np.allclose(f["velocity"], [0.0, 0.0, -1.0])
    centre = np.column_stack([f["parent"] * 0.1, np.zeros(len(f["parent"])), np.zeros(len(f["parent"]))])
    assert np.all(np.linalg.norm(f["position"] - centre, axis=1) <= 0.01 - f["diameter"] / 2 + 1e-12)
    # The ledger balances (SPEC §8).
    ledger = model.ledger()
    assert ledger["events"] == 40
    assert ledger["parent"] == pytest.approx(40 * m, rel=1e-12)
    assert abs(ledger["parent"] - ledger["fragments"] - ledger["banked"] - ledger["lost"]) \
        <= 1e-12 * ledger["parent"]
    assert ledger["fragments"] == pytest.approx(f["mass"].sum(), rel=1e-12)
    assert np.all(out["breakages"]["mass_error"] <= 1e-12)
    state = model.particles()
    assert not state["alive"][ids].any() and state["alive"][f["id"]].all()
    # Fresh siblings overlapping each other repel with the §9 coefficient.
    a, b = f["id"][first][:2]
    assert model.sibling_force_scale([a], [b])[0] in (0.2, 1.0)


def test_damage_below_fracture_energy(copper):
    model = dembreak.BreakageModel([copper], {"seed": 2})
    ids, m = particles(model, copper, 10)
    ef = model.particles()["fracture_energy"]
    e_spec = 0.5 * ef.min()
    model.contact_end(ids, -1, e_spec * m, 0.0)
    assert model.apply()["removed"].size == 0
    after = model.particles()["fracture_energy"]
    assert np.allclose(after, ef * (1 - dembreak.damage(e_spec / ef, copper.gamma)), rtol=1e-14)


def test_particle_pair_split(copper):
    # Two particles of the same material: each gets ½(E_norm + E_tang) (III.1).
    model = dembreak.BreakageModel([copper], {"seed": 9})
    ids, m = particles(model, copper, 2)
    ef = model.particles()["fracture_energy"]
    e = 1.9 * ef.min() * m  # each receives 0.95·min(Ef)·m: damaged, not broken
    model.contact_end([ids[0]], [ids[1]], e, 0.0)
    assert model.apply()["removed"].size == 0
    expected = ef * (1 - dembreak.damage(0.5 * e / (ef * m), copper.gamma))
    assert np.allclose(model.particles()["fracture_energy"], expected, rtol=1e-14)


def test_errors_name_the_parameter(copper):
    with pytest.raises(dembreak.InvalidParameter, match="elastic is required"):
        dembreak.BreakageModel([{**copper.to_dict(), "elastic": None}])
    with pytest.raises(dembreak.InvalidParameter, match="mass_balance = 'sometimes'"):
        dembreak.BreakageModel([copper], {"mass_balance": "sometimes"})
    with pytest.raises(dembreak.ParseError, match="options: colour is not an option"):
        dembreak.BreakageModel([copper], {"colour": "red"})
    model = dembreak.BreakageModel([copper])
    with pytest.raises(dembreak.InvalidParameter, match=r"diameter\[1\] = -1"):
        model.add_particles([0.01, -1.0], [1e-3, 1e-3])
    with pytest.raises(dembreak.InvalidParameter, match=r"material\[0\] = 3"):
        model.add_particles([0.01], [1e-3], material=[3])
    ids = model.add_particles([0.01], [1e-3])
    with pytest.raises(dembreak.InvalidParameter, match=r"first\[0\] = 7"):
        model.contact_end([7], [-1], [1.0], [0.0])
    with pytest.raises(dembreak.InvalidParameter, match=r"e_norm\[0\] = nan"):
        model.contact_end(ids, [-1], [float("nan")], [0.0])
    with pytest.raises(dembreak.InvalidParameter, match=r"stiffness\[0\] = -5"):
        model.contact_end(ids, [-1], [1.0], [0.0], stiffness=[-5.0])
    assert len(model) == 1


def test_compression_and_the_cascade_through_close(copper):
    # Two particles squeezed between plates: a–b share ½ (equal materials, SPEC §10), each plate
    # contact the whole overlap. Work past a's capacity queues it; close(ids) ends its contacts,
    # and the energy given to b in that end breaks b in the next round.
    model = dembreak.BreakageModel([copper], {"seed": 3})
    (a, b), m = particles(model, copper, 2)
    model.contact_begin([a, a, b], [-1, b, -1])
    assert np.allclose(model.compression_share([a, a], [b, -1]), [0.5, 1.0])
    ef = model.particles()["fracture_energy"]
    model.compression([a, b], [0.5 * ef[a] * m, 0.1 * ef[b] * m])
    assert model.pending == 0
    model.compression([a], [0.6 * ef[a] * m])
    assert model.pending == 1
    rounds = []

    open_ = {a: [(-1, 0.0), (b, 5 * 4 * dembreak.e50(copper, 0.02) * m)], b: [(-1, 0.0)]}

    def close(ids):  # a: its plate and a–b (the latter breaks b); b: its plate
        rounds.append(list(ids))
        ended = [(i, j, e) for i in ids for j, e in open_[i]]
        return {"first": [c[0] for c in ended], "second": [c[1] for c in ended],
                "e_norm": [c[2] for c in ended], "e_tang": 0.0, "overlap": 1e-6}

    out = model.apply(close)
    assert rounds[0] == [a] and rounds[1] == [b]
    assert sorted(out["removed"]) == [a, b]
    assert list(out["breakages"]["compression"]) == [True, False]  # uid order: a, b
    assert model.particles()["alive"].sum() == len(out["fragments"]["id"])


def test_compression_checks_its_input(copper):
    model = dembreak.BreakageModel([copper], {"seed": 3})
    ids, _ = particles(model, copper, 1)
    with pytest.raises(dembreak.InvalidParameter, match="work"):
        model.compression(ids, [float("nan")])
    with pytest.raises(dembreak.InvalidParameter, match="ids"):
        model.compression([7], [1.0])


def test_a_bad_option_reads_as_in_a_scenario_file(copper, failure, tmp_path):
    # The message of a bad value, written out here: the same text from BreakageModel's options,
    # a scenario file's "breakage" section (minidem) and dembreak-calc's flags (io/options.hpp).
    bad = "family_rule = 'magic' is invalid: must be one of batch, weighted, capped"
    with pytest.raises(dembreak.InvalidParameter) as e:
        dembreak.BreakageModel([copper], {"family_rule": "magic"})
    assert str(e.value) == "options: " + bad
    with pytest.raises(dembreak.InvalidParameter) as e:
        dembreak.family_set(copper, 10.0, options={"family_rule": "magic"})
    assert str(e.value) == "options: " + bad
    assert failure("DEMBREAK_CALC", "families", "--material", MATERIALS / "copper_ore.json",
                   "--t10", 10, "--count", 5, "--seed", 1,
                   "--family-rule", "magic") == "dembreak-calc: " + bad
    scenario = pathlib.Path(os.environ.get("DEMBREAK_SCENARIOS", "")) / "drop.json"
    assert failure("DEMBREAK_MINIDEM", "run", scenario, "--out", tmp_path,
                   "--set", '/breakage/family_rule="magic"') == f"minidem: {scenario}: breakage.{bad}"
