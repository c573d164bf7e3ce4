"""ledlib.paper.verdicts.verdict_table: the verdicts as one table, row for row."""

from ledlib.paper.verdicts import _readable, verdict_table, verdicts


def test_one_row_per_verdict_in_order():
    table = verdict_table()
    results = verdicts()
    assert list(table.columns) == ["eq", "name", "equal", "reading", "what differs"]
    assert list(zip(table["eq"], table["name"], strict=True)) == [(v.eq, v.name) for v in results]
    assert table["equal"].tolist() == [v.equal for v in results]
    assert table["reading"].tolist() == [v.reading for v in results]


def test_what_differs_is_empty_exactly_where_equal():
    table = verdict_table()
    assert (table["what differs"] == "").tolist() == [not v.details for v in verdicts()]
    assert not table["what differs"].str.contains(r"\\dot|\*\*|_\{", regex=True).any()


def test_readable_rewrites_sympy_strings():
    assert _readable(r"derived − printed = D_{34}*\ddot{q}_{3} + \dot{q}_{3}**2*h_{433}") == \
        "derived − printed = D34·q̈3 + q̇3²·h433"
    assert _readable("printed h_122 ≡ 0 — h_112 meant") == "printed h122 ≡ 0 — h112 meant"
