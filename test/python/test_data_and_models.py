"""StreamingScorer, NormalizationStats files, load_dataset, doctor and RewardModel against the
tools that share their C++ code."""
import csv
import json
import threading

import numpy as np
import pytest

import synil
from conftest import SOURCE, run_tool


def test_version_is_the_packages():
    text = (SOURCE / "package.xml").read_text()
    version = text.split("<version>")[1].split("</version>")[0]
    assert synil.__version__ == version
    assert len(synil.git_hash) >= 7


def test_load_dataset_returns_the_csv_rows(demo_csv):
    path, rows = demo_csv
    data = synil.load_dataset(str(path), format="csv")
    assert (data["state_dim"], data["action_dim"]) == (4, 2)
    assert data["state_names"] == ["s_0", "s_1", "s_2", "s_3"]
    assert [e["name"] for e in data["episodes"]] == [f"ep{i}" for i in range(10)]
    for episode, expected in zip(data["episodes"], rows):
        np.testing.assert_array_equal(episode["states"], expected[:, :4])
        np.testing.assert_array_equal(episode["actions"], expected[:, 4:])
        assert episode["states"].dtype == np.float64 and episode["states"].flags.c_contiguous


def test_load_dataset_errors_name_the_file(workdir):
    missing = workdir / "nothing.csv"
    with pytest.raises(synil.InputError, match=str(missing)):
        synil.load_dataset(str(missing))
    bad = workdir / "bad.csv"
    bad.write_text("episode,s_0,a_0\nep0,1.0,2.0\nep0,1.0\n")
    with pytest.raises(synil.InputError, match="bad.csv:3"):
        synil.load_dataset(str(bad))
    with pytest.raises(synil.InputError, match="format"):
        synil.load_dataset(str(bad), format="parquet")


def test_stats_files_round_trip_and_match_the_tool(demo_csv, workdir):
    path, _ = demo_csv
    run_tool("synil_score", "--input", path, "--output", workdir / "s.csv", "--stats-out",
             workdir / "tool_stats.yaml", "--quiet")
    from_tool = synil.NormalizationStats.load(str(workdir / "tool_stats.yaml"))
    fitted = synil.NormalizationStats.fit(synil.load_dataset(str(path)))
    np.testing.assert_array_equal(from_tool.mean, fitted.mean)
    np.testing.assert_array_equal(from_tool.std, fitted.std)
    assert from_tool.count == fitted.count == 1330
    fitted.save(str(workdir / "py_stats.yaml"))
    again = synil.NormalizationStats.load(str(workdir / "py_stats.yaml"))
    np.testing.assert_array_equal(again.scale, fitted.scale)
    assert again.names == fitted.names
    # The tool reads what the binding wrote.
    run_tool("synil_score", "--input", path, "--output", workdir / "s2.csv", "--stats-in",
             workdir / "py_stats.yaml", "--quiet")
    assert (workdir / "s.csv").read_text() == (workdir / "s2.csv").read_text()


def test_stats_errors_name_file_and_episode(workdir):
    broken = workdir / "broken.yaml"
    broken.write_text("state_dim: 2\n")
    with pytest.raises(synil.InputError, match="broken.yaml"):
        synil.NormalizationStats.load(str(broken))
    states = np.zeros((10, 2))
    states[4, 1] = np.nan
    with pytest.raises(synil.InputError, match="episode 'walk': non-finite value nan at step 4"):
        synil.NormalizationStats.fit([{"name": "walk", "states": states,
                                       "actions": np.zeros((10, 1))}])
    with pytest.raises(synil.InputError, match="10 state rows but 9 action rows"):
        synil.NormalizationStats.fit([(np.zeros((10, 2)), np.zeros((9, 1)))])


def test_streaming_scorer_agrees_with_the_batch_scorer(demo_csv):
    path, _ = demo_csv
    data = synil.load_dataset(str(path))
    stats = synil.NormalizationStats.fit(data)
    streaming = synil.StreamingScorer(stats, horizon=20, stride=5)
    for episode in data["episodes"][:3]:
        streaming.reset()
        live = []
        for state, action in zip(episode["states"], episode["actions"]):
            result = streaming.push(state, action)
            if result is not None:
                live.append(result)
        batch = synil.score(np.hstack([episode["states"], episode["actions"]]), 20, 5, 0.05, stats)
        assert [r["window_start"] for r in live] == list(batch["window_start"])
        # Running sums, not a fresh decomposition of the window: equal to rounding.
        np.testing.assert_allclose([r["score"] for r in live], batch["score"], rtol=1e-9)
    assert streaming.samples_since_reset == len(data["episodes"][2]["states"])


def test_streaming_scorer_refuses_bad_samples():
    stats = synil.NormalizationStats.fit([(np.random.default_rng(1).normal(size=(30, 3)),
                                           np.random.default_rng(2).normal(size=(30, 2)))])
    scorer = synil.StreamingScorer(stats, horizon=10)
    with pytest.raises(synil.InputError, match="state: 2 values, expected 3"):
        scorer.push(np.zeros(2), np.zeros(2))
    with pytest.raises(synil.InputError, match="dtype int64"):
        scorer.push(np.zeros(3, dtype=np.int64), np.zeros(2))
    with pytest.raises(synil.InputError):
        scorer.push(np.array([0.0, np.nan, 0.0]), np.zeros(2))
    assert scorer.samples_since_reset == 0
    with pytest.raises(synil.InputError, match="horizon"):
        synil.StreamingScorer(stats, horizon=1)


def test_doctor_is_synil_doctors_json(demo_csv, workdir):
    path, _ = demo_csv
    run_tool("synil_doctor", "--input", path, "--json", workdir / "doctor.json", "--quiet",
             "--fail-on", "never")
    expected = json.loads((workdir / "doctor.json").read_text())
    report = synil.doctor(str(path))
    assert report == expected
    assert len(report["episodes"]) == 10
    with pytest.raises(synil.InputError, match="horizon"):
        synil.doctor(str(path), horizon=0)
    # Statistics as a file or an object: the same report as the tool's --stats-in.
    stats = synil.NormalizationStats.fit(synil.load_dataset(str(path)))
    stats.save(str(workdir / "stats.yaml"))
    run_tool("synil_doctor", "--input", path, "--stats-in", workdir / "stats.yaml", "--json",
             workdir / "doctor_stats.json", "--quiet", "--fail-on", "never")
    with_file = synil.doctor(str(path), stats=str(workdir / "stats.yaml"))
    assert with_file == json.loads((workdir / "doctor_stats.json").read_text())
    with_object = synil.doctor(str(path), stats=stats)
    assert with_object["episodes"] == with_file["episodes"]


@pytest.fixture
def reward_model(demo_csv, workdir):
    path, _ = demo_csv
    model = workdir / "reward.pt"
    run_tool("synil_train_reward", "--input", path, "--config",
             SOURCE / "test/data/tiny_learning.yaml", "--out", model, "--quiet")
    return path, model


def test_reward_model_predicts_what_the_tool_annotates(reward_model, workdir):
    path, model_path = reward_model
    run_tool("synil_reward_annotate", "--input", path, "--reward-model", model_path, "--output",
             workdir / "rewards.csv")
    expected = {}
    with open(workdir / "rewards.csv") as f:
        for row in csv.DictReader(f):
            expected.setdefault(row["episode"], []).append(float(row["reward"]))
    model = synil.RewardModel.load(str(model_path))
    assert (model.state_dim, model.action_dim) == (4, 2)
    assert model.info["horizon"] == 20 and model.info["synil_version"].startswith("synil ")
    for episode in synil.load_dataset(str(path))["episodes"]:
        got = model.predict(episode["states"], episode["actions"])
        np.testing.assert_array_equal(got, np.array(expected[episode["name"]]))


def test_reward_model_refuses_bad_input(reward_model, workdir):
    _, model_path = reward_model
    model = synil.RewardModel.load(str(model_path))
    with pytest.raises(synil.InputError, match=r"states \(T, 3\).*takes \(T, 4\)"):
        model.predict(np.zeros((5, 3)), np.zeros((5, 2)))
    with pytest.raises(synil.InputError, match="5 states but 4 actions"):
        model.predict(np.zeros((5, 4)), np.zeros((4, 2)))
    states = np.zeros((5, 4))
    states[2, 1] = np.inf
    with pytest.raises(synil.InputError, match="states: non-finite value inf at step 2, column 1"):
        model.predict(states, np.zeros((5, 2)))
    np.testing.assert_array_equal(model.predict(np.zeros((5, 4), np.float32), np.zeros((5, 2))),
                                  model.predict(np.zeros((5, 4)), np.zeros((5, 2))))
    not_a_model = workdir / "junk.pt"
    not_a_model.write_text("junk")
    with pytest.raises(synil.InputError, match="junk.pt"):
        synil.RewardModel.load(str(not_a_model))


def test_the_gil_is_released_while_predicting(reward_model):
    _, model_path = reward_model
    model = synil.RewardModel.load(str(model_path))
    rng = np.random.default_rng(11)
    states, actions = rng.normal(size=(400000, 4)), rng.normal(size=(400000, 2))
    worker = threading.Thread(target=model.predict, args=(states, actions))
    ticks = 0
    worker.start()
    while worker.is_alive():
        ticks += 1
    worker.join()
    assert ticks > 10000
