"""The data tables: every parameter has its provenance, and bad cells are named."""


from varp.claims import evaluate, read_claims
from varp.kelly.report import KELLY_CLAIMS
from varp.kelly.setups import KELLY_SCHEMA, KELLY_TABLE, kelly_rows, kelly_setup
from varp.tables import split_rows


def test_every_row_loads_and_builds_a_setup():
    rows = kelly_rows()
    assert {f"fig{n:02d}" for n in range(2, 15)} <= set(rows)
    for exp in rows:
        setup = kelly_setup(exp)
        assert setup.alpha > 0 and setup.t_final > 0


def test_provenance_names_every_parameter_once():
    for exp, row in kelly_rows().items():
        params = set(KELLY_SCHEMA) - {"figure", "label"}
        assert set(row["stated"]) | set(row["chosen"]) == params, exp
        assert not set(row["stated"]) & set(row["chosen"]), exp


def test_captions_values_are_in_the_table():
    rows = kelly_rows()
    assert (rows["fig03"]["alpha"], rows["fig03"]["Ca_T"], rows["fig03"]["Cr_O"]) == (0.2, 4.0, (3.0,))
    assert rows["fig07"]["lr_O"] == (3.0,)
    assert rows["fig09"]["Ca_T"] == 10.0 and rows["fig09"]["la_T"] == 30.0
    assert [rows[f"fig{n}"]["theta0_deg"] for n in (11, 12, 13, 14)] == [0.0, 90.0, 180.0, 270.0]


def test_overrides_replace_values_and_are_checked():
    setup = kelly_setup("fig03", {"alpha": 0.5, "h": None})
    assert setup.alpha == 0.5 and setup.h == 0.01 and setup.overrides == {"alpha": 0.5}
    setup = kelly_setup("fig06", {"Cr_O": "1 1 1 1"})
    assert [o.Cr for o in setup.obstacles] == [1.0] * 4


def test_split_rewrites_only_changed_rows(tmp_path):
    table = tmp_path / "kelly_experiments.csv"
    table.write_text(KELLY_TABLE.read_text())
    out = tmp_path / "params"
    assert len(split_rows(table, out, KELLY_SCHEMA, ("figure", "label"))) == len(kelly_rows())
    assert split_rows(table, out, KELLY_SCHEMA, ("figure", "label")) == []
    lines = table.read_text().splitlines()
    lines[2] = lines[2].replace(",0.2,4.5,", ",0.3,4.5,", 1)  # fig03's alpha
    table.write_text("\n".join(lines) + "\n")
    changed = split_rows(table, out, KELLY_SCHEMA, ("figure", "label"))
    assert [p.name for p in changed] == ["fig03.json"]


def test_every_claim_refers_to_known_experiments_and_metrics():
    claims = read_claims(KELLY_CLAIMS, "kelly")
    rows = kelly_rows()
    assert {c["experiment"] for c in claims} <= set(rows)
    assert {c["reference"] for c in claims if c["reference"]} <= set(rows)
    assert {f"fig{n:02d}" for n in range(2, 15)} <= {c["experiment"] for c in claims}


def test_evaluate_compares_with_a_reference_and_fails_on_nan():
    common = dict(experiment="a", negated=False, margin=0.0, expected="holds", why="")
    claims = [dict(common, claim="quicker", kind="quicker_than", cls="comparative", metric="t", op="<",
                   threshold=1.0, reference="b"),
              dict(common, claim="arrives", kind="reaches", cls="absolute", metric="u", op="<=",
                   threshold=1.0, reference="")]
    table = evaluate(claims, {"a": {"t": 5.0, "u": float("nan")}, "b": {"t": 6.0, "u": 0.0}})
    assert table["verdict"].tolist() == ["holds", "fails"]


# ---- the sphere table (Figures 15-20) --------------------------------------------------------
from varp.mvarp.report import SPHERE_CLAIMS  # noqa: E402
from varp.mvarp.setups import SPHERE_SCHEMA, figure_of, sphere_rows, sphere_setup  # noqa: E402


def test_every_sphere_panel_builds_a_setup_on_the_sphere():
    rows = sphere_rows()
    assert {figure_of(p) for p in rows} == {"fig15", "fig16", "fig17", "fig17_core", "fig18", "fig19", "fig20"}
    assert [p for p in rows if figure_of(p) == "fig20"] == ["fig20a", "fig20b", "fig20c", "fig20d"]
    for panel in rows:
        s = sphere_setup(panel)
        for point in (s.x0, *(src.position for src in s.sources)):
            assert abs(sum(c * c for c in point) - 1.0) < 1e-12
        assert abs(sum(a * b for a, b in zip(s.x0, s.v0))) < 1e-12  # v0 tangent at x0


def test_sphere_captions_values_are_in_the_table():
    rows = sphere_rows()
    assert [rows[p]["alpha"] for p in ("fig15a", "fig15b", "fig15c", "fig15d")] == [1.0, 2.5, 3.0, 4.0]
    assert [rows[p]["steps"] for p in ("fig15a", "fig15d", "fig16")] == [500, 5000, 500]
    assert (rows["fig16"]["alpha"], rows["fig16"]["Ca_T"]) == (4.0, 7.0)
    assert (rows["fig17"]["Ca_T"], rows["fig17"]["Cr_T"], rows["fig17"]["Cr_O"]) == (5.0, 0.3, (2.0,))
    assert (rows["fig20b"]["Cr_O"], rows["fig20b"]["lr_O"]) == ((2.0,), (0.07,))
    assert (rows["fig20d"]["Ca_T"], rows["fig20d"]["alpha"]) == (10.0, 4.0)


def test_sphere_provenance_names_every_parameter_once():
    for panel, row in sphere_rows().items():
        assert set(row["stated"]) | set(row["chosen"]) == set(SPHERE_SCHEMA), panel
        assert not set(row["stated"]) & set(row["chosen"]), panel


def test_every_sphere_claim_refers_to_known_panels():
    claims = read_claims(SPHERE_CLAIMS, "sphere")
    rows = sphere_rows()
    assert {c["experiment"] for c in claims} == set(rows)
    assert {c["reference"] for c in claims if c["reference"]} <= set(rows)
