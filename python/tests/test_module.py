"""semiactive, the Python module: the same numbers as the command line, physics checks, errors."""

import csv
import json
import threading

import numpy as np
import pytest

import semiactive
from conftest import DATA, SEDAN, physical, write_scenarios


def test_vehicle_load_gives_the_files_parameters_and_replace_a_checked_copy():
    v = semiactive.Vehicle.load(str(SEDAN))
    assert v.name == "sedan"
    assert v.sprung_mass > 0 and v.front.spring_stiffness > 0 and v.damper.c_max > v.damper.c_min
    heavier = v.replace(sprung_mass=v.sprung_mass + 200.0, **{})
    stiffer = v.replace({"front.spring_stiffness": 2 * v.front.spring_stiffness})
    assert heavier.sprung_mass == v.sprung_mass + 200.0
    assert stiffer.front.spring_stiffness == 2 * v.front.spring_stiffness
    assert stiffer.rear.spring_stiffness == v.rear.spring_stiffness
    # The original is unchanged.
    assert v.front.spring_stiffness == stiffer.front.spring_stiffness / 2
    with pytest.raises(ValueError, match="sprung_mass"):
        v.replace(sprung_mass=-1.0)
    with pytest.raises(ValueError, match="no_such_parameter"):
        v.replace(no_such_parameter=1.0)


def test_model_equals_the_cli_json_to_the_last_bit(cli):
    expected = json.loads(cli("model", "--vehicle", SEDAN, "--ts", 0.01, "--measurements", "production",
                              "--json").stdout)
    got = semiactive.model(semiactive.Vehicle.load(str(SEDAN)), ts=0.01, measurements="production")
    for key in ("vehicle", "ts", "measurements", "state_names", "road_names", "input_names", "output_names"):
        assert got[key] == expected[key], key
    for key in ("A", "B1", "B2", "C", "D1", "D2", "Ad", "B1d", "B2d"):
        assert got[key].dtype == np.float64
        np.testing.assert_array_equal(got[key], np.asarray(expected[key], dtype=float), err_msg=key)


def test_model_discrete_poles_are_the_exponentials_of_the_continuous_ones():
    m = semiactive.model(str(SEDAN), ts=0.005)
    # Zero-order hold: Ad = exp(A Ts), so eig(Ad) = exp(eig(A) Ts) (an independent check of the matrices).
    continuous = np.sort_complex(np.exp(np.linalg.eigvals(m["A"]) * 0.005))
    discrete = np.sort_complex(np.linalg.eigvals(m["Ad"]))
    np.testing.assert_allclose(discrete, continuous, rtol=1e-9, atol=1e-12)
    assert np.all(np.abs(discrete) < 1.0)  # the passive car is stable


def test_load_scenario_applies_dotted_overrides_and_names_the_key_of_an_error(tmp_path):
    bumps, _ = write_scenarios(tmp_path)
    s = semiactive.load_scenario(str(bumps), {"scenario.duration": 0.25, "sensors.seed": 9})
    assert s.name == "bumps" and s.duration_s == 0.25 and s.steps() == 50
    with pytest.raises(ValueError, match=r"bumps\.toml.*sensors\.no_such_key"):
        semiactive.load_scenario(str(bumps), {"sensors.no_such_key": 1})
    with pytest.raises(ValueError, match=r"scenario\.duration"):
        semiactive.load_scenario(str(bumps), {"scenario.duration": "long"})
    with pytest.raises(ValueError, match="missing.toml"):
        semiactive.load_scenario(str(tmp_path / "missing.toml"))


def test_simulate_equals_what_the_cli_writes(cli, tmp_path):
    bumps, _ = write_scenarios(tmp_path)
    cli("simulate", "--scenario", bumps, "--controller", "sh-add", "--out", tmp_path / "cli")
    expected = json.loads((tmp_path / "cli" / "sh-add.json").read_text())
    result = semiactive.simulate(semiactive.load_scenario(str(bumps)), "sh-add")
    assert physical(result.metrics) == physical(expected["metrics"])
    assert result.metrics.keys() == expected["metrics"].keys()
    with open(tmp_path / "cli" / "sh-add.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, values = rows[0], np.asarray(rows[1:], dtype=float)
    assert header == semiactive.log_columns() == list(result.log)
    for j, column in enumerate(header):
        if column == "controller_time_us":  # measured, not computed
            continue
        np.testing.assert_array_equal(result.log[column], values[:, j], err_msg=column)
    # Two logs: one row per control period, one per plant step.
    assert len(result.log["time"]) == 100
    assert len(result.plant_log["time"]) == round(100 * result.ts / result.plant_step)
    frame = result.log.to_pandas()
    assert list(frame.columns) == header and len(frame) == 100


def test_simulate_settings_change_the_law_as_its_table_would(tmp_path):
    bumps, _ = write_scenarios(tmp_path)
    scenario = semiactive.load_scenario(str(bumps))
    from_settings = semiactive.simulate(scenario, "sh-add", {"alpha": 40.0})
    from_file = semiactive.simulate(semiactive.load_scenario(str(bumps), {"controllers.sh-add.alpha": 40.0}),
                                    "sh-add")
    default = semiactive.simulate(scenario, "sh-add")
    assert physical(from_settings.metrics) == physical(from_file.metrics)
    assert physical(from_settings.metrics) != physical(default.metrics)
    with pytest.raises(ValueError, match="no_such_setting"):
        semiactive.simulate(scenario, "sh-add", {"no_such_setting": 1.0})


def test_simulate_releases_the_gil(tmp_path):
    bumps, _ = write_scenarios(tmp_path, duration=2.0)
    scenario = semiactive.load_scenario(str(bumps))
    ticks = 0
    worker = threading.Thread(target=semiactive.simulate, args=(scenario, "lpv-mpc"))
    worker.start()
    while worker.is_alive():  # runs only if the simulation does not hold the GIL
        ticks += 1
    worker.join()
    assert ticks > 1000


def test_controllers_lists_the_laws_with_a_description():
    laws = semiactive.controllers()
    assert {"passive", "sh-add", "lpv-mpc"} <= set(laws)
    assert all(isinstance(law["description"], str) and law["description"] for law in laws.values())
    with pytest.raises(ValueError, match="unknown"):
        semiactive.simulate(str(SEDAN.parent.parent / "study" / "slides-bumps.toml"), "no-such-law")


def test_controllers_settings_are_the_keys_the_law_accepts_with_its_defaults(tmp_path):
    """Every listed key is accepted by the law, and giving every default explicitly changes nothing; a key
    not listed is rejected: the list is the reader's own."""
    laws = semiactive.controllers()
    assert laws["passive"]["settings"] == {}
    assert laws["sh-add"]["settings"].keys() == {"alpha"}
    mpc = laws["lpv-mpc"]["settings"]
    assert {"tuning", "horizon", "heave_acceleration_weight", "roll_weight", "kappa", "preview"} <= set(mpc)
    assert mpc["tuning"] == "balanced" and isinstance(mpc["horizon"], int)
    # The MPC's defaults scale with the car (the presets' normalising bounds).
    heavy = semiactive.Vehicle.load(str(SEDAN)).replace(sprung_mass=2500.0)
    assert semiactive.controllers(heavy)["lpv-mpc"]["settings"].keys() == mpc.keys()

    bumps, _ = write_scenarios(tmp_path, duration=0.2)
    scenario = semiactive.load_scenario(str(bumps))
    for name, law in laws.items():
        if name == "optimal-mpc":  # IPOPT: seconds per run, and its keys are read as the others'
            continue
        if name == "replay":  # plays the file it must be given (tests/catalogue/replay_law_test.cpp)
            continue
        defaults = {k: v for k, v in law["settings"].items() if v is not None}
        plain = semiactive.simulate(scenario, name)
        explicit = semiactive.simulate(scenario, name, defaults)
        assert physical(explicit.metrics) == physical(plain.metrics), name
        with pytest.raises(ValueError, match=f"controllers.{name}.no_such_setting: unknown key"):
            semiactive.simulate(scenario, name, {"no_such_setting": 1.0})


def test_load_scenario_takes_keys_of_the_vehicle_file(tmp_path):
    bumps, _ = write_scenarios(tmp_path)
    s = semiactive.load_scenario(str(bumps), {"vehicle.body.sprung_mass": 1600.0, "vehicle.damper.c_max": 5000})
    nominal = semiactive.Vehicle.load(str(SEDAN))
    assert s.vehicle.sprung_mass == 1600.0 and s.vehicle.damper.c_max == 5000.0
    assert s.vehicle.roll_inertia == nominal.roll_inertia
    with pytest.raises(ValueError, match="body.sprung_mas: unknown key"):
        semiactive.load_scenario(str(bumps), {"vehicle.body.sprung_mas": 1600.0})
    with pytest.raises(ValueError, match="sprung_mass"):
        semiactive.load_scenario(str(bumps), {"vehicle.body.sprung_mass": -5.0})


def small_qp(N=6, lower=-np.inf):
    """x+ = 0.9 x + 0.5 u, cost sum x^2 + 0.1 u^2 (+ terminal x^2), x0 = 1, u >= lower."""
    stage = {"A": np.array([[0.9]]), "B": np.array([[0.5]]), "b": np.zeros(1), "Q": np.eye(1),
             "S": np.zeros((1, 1)), "R": 0.1 * np.eye(1), "q": np.zeros(1), "r": np.zeros(1),
             "lbu": np.array([lower]), "ubu": np.array([np.inf])}
    return {"format": "ocp-qp/1", "N": N, "nx": 1, "nu": 1, "x0": np.array([1.0]), "stages": [stage] * N,
            "terminal": {"Q": np.eye(1), "q": np.zeros(1)}}


def condensed_optimum(N=6):
    """The unconstrained optimum from the condensed normal equations (an independent method)."""
    a, b = 0.9, 0.5
    G = np.array([[a ** (k - j - 1) * b if j < k else 0.0 for j in range(N)] for k in range(1, N + 1)])
    f = np.array([a ** k for k in range(1, N + 1)])
    u = np.linalg.solve(G.T @ G + 0.1 * np.eye(N), -G.T @ f)
    return u


def test_solve_qp_accurate_matches_the_condensed_optimum_and_a_file_gives_the_same(tmp_path):
    solution = semiactive.solve_qp(small_qp(), mode="accurate")
    assert solution["status"] == "solved"
    np.testing.assert_allclose(solution["u"][:, 0], condensed_optimum(), atol=1e-5)
    np.testing.assert_allclose(solution["x"][0], [1.0])
    document = json.loads(json.dumps(semiactive._as_document(small_qp())))
    (tmp_path / "qp.json").write_text(json.dumps(document))
    from_file = semiactive.solve_qp(str(tmp_path / "qp.json"), mode="accurate")
    np.testing.assert_array_equal(from_file["u"], solution["u"])


def test_solve_qp_keeps_the_bounds_and_reports_a_bad_problem():
    bounded = semiactive.solve_qp(small_qp(lower=-0.3), mode="accurate")
    assert bounded["u"].min() >= -0.3 - 1e-9
    assert condensed_optimum().min() < -0.3  # the bound is active
    bad = small_qp()
    bad["stages"] = bad["stages"][:3]
    with pytest.raises(ValueError, match="stages"):
        semiactive.solve_qp(bad)
    with pytest.raises(ValueError, match="mode"):
        semiactive.solve_qp(small_qp(), mode="fast")


def test_design_observer_places_the_poles_in_the_disk():
    gain = semiactive.design_observer(str(SEDAN), method="riccati", interior_samples=10)
    assert gain["L"].shape == (18, 8)
    assert np.all(np.isfinite(gain["L"]))
    poles = gain["poles"][:, 0] + 1j * gain["poles"][:, 1]
    assert len(poles) == 18
    assert np.max(np.abs(poles - gain["mu"])) < gain["radius"]
    assert np.max(np.abs(poles - gain["mu"])) == pytest.approx(gain["disk_distance"], rel=1e-9)
    with pytest.raises(ValueError, match="unknown setting"):
        semiactive.design_observer(str(SEDAN), no_such=1)


def test_limit_returns_the_sequence_its_metrics_and_is_no_worse_than_its_starts(tmp_path):
    """semiactive.limit: the clairvoyant optimum of a short class C run; its sequence replayed by the `replay`
    law gives its metrics, and its objective is no worse than that of any start."""
    scenario = semiactive.load_scenario(str(DATA / "scenarios" / "iso-c-50kmh.toml"), {"scenario.duration": 0.5})
    result = semiactive.limit(scenario, tyre_load_weight=10.0, starts=["skyhook"], max_iterations=8)
    commands = result["commands"]
    assert commands.shape == (100, 4)
    c_min, c_max = scenario.vehicle.damper.c_min, scenario.vehicle.damper.c_max
    assert commands.min() >= c_min and commands.max() <= c_max
    limit = result["limit"]
    assert [s["name"] for s in limit["starts"]] == ["passive", "skyhook"]
    assert all(limit["objective"]["cost"] <= s["cost"] for s in limit["starts"])
    assert limit["objective"]["comfort_metric"] == "heave_acceleration_wk_rms"  # the default
    assert limit["metrics"]["heave_acceleration_wk_rms"] < limit["passive"]["heave_acceleration_wk_rms"]
    # The objective's comfort term is the square of the metric the replay reports.
    assert limit["objective"]["comfort_mean_square"] == pytest.approx(
        limit["metrics"]["heave_acceleration_wk_rms"] ** 2, rel=1e-10)
    assert result["front"] is None
    lines = ["step,command_fl,command_fr,command_rl,command_rr"]
    lines += [f"{k}," + ",".join(repr(float(v)) for v in row) for k, row in enumerate(commands)]
    (tmp_path / "c.csv").write_text("\n".join(lines) + "\n")
    replay = semiactive.simulate(scenario, "replay", {"file": str(tmp_path / "c.csv")})
    assert replay.metrics["heave_acceleration_rms"] == limit["metrics"]["heave_acceleration_rms"]
