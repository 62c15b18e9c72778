"""`blocks experiment chapter72` on miniature copies of its studies: the three sweeps run and
the summary holds Fig. 7.16, Fig. 7.17, Table 7.8 and the comparison tables."""

from __future__ import annotations

from pathlib import Path

import yaml

from runner import chapter72

ROOT = Path(__file__).resolve().parents[1]


def _mini(src: str, dst: Path, **changes) -> None:
    data = yaml.safe_load((ROOT / "studies" / src).read_text())
    data["graphs"] = {k: str((ROOT / "studies" / v).resolve())
                      for k, v in data["graphs"].items()}
    data.update(changes)
    for cond in data.get("conditions", {}).values():
        cond["sets"] = [s.replace("=../", f"={ROOT}/") for s in cond.get("sets", [])]
    dst.write_text(yaml.safe_dump(data))


def test_chapter72_runs_its_studies_and_writes_every_table(tmp_path):
    studies = tmp_path / "studies"
    studies.mkdir()
    short = {"duration": 8.0, "window": [6.5, 8.0], "seeds": [0]}
    _mini("reflex_conditions.yaml", studies / "reflex_conditions.yaml", **short,
          conditions={"clean": {}, "delay": {"sensor_delay": "12ms"}})
    _mini("fig7_16_replacement.yaml", studies / "fig7_16_replacement.yaml", **short,
          grid={"mn": ["stance", "swing", "touchdown", "liftoff"], "share": [0.0, 0.5]})
    models = yaml.safe_load((ROOT / "studies" / "fig7_17_models.yaml").read_text())
    _mini("fig7_17_models.yaml", studies / "fig7_17_models.yaml", **short,
          graphs={g: str((ROOT / "studies" / models["graphs"][g]).resolve())
                  for g in ("m4", "m9", "m11")},
          conditions={k: models["conditions"][k] for k in ("clean", "delay")},
          grid={"situation": {k: models["grid"]["situation"][k] for k in ("40", "60")}})
    summary = chapter72.run_all(tmp_path / "out", workers=2, studies=studies).read_text()
    for heading in ("Fig. 7.16", "Fig. 7.17", "Table 7.8", "Table 7.9", "Table 7.11"):
        assert heading in summary, heading
    assert "| liftoff |" in summary and "m11 | " in summary
    assert (tmp_path / "out" / "figures" / "fig7_17_delay.png").exists()
