"""The s-expression reader: positions of every token, unbalanced parentheses, totality."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from mmrf_cli.pddl.sexpr import MAX_DEPTH, SList, Word, lispify, read


def test_words_and_lists_keep_line_and_column():
    nodes, findings = read(
        "(define (domain Blocks)\n  ; a comment (with parens)\n  (:types block))"
    )
    assert findings == ()
    (define,) = nodes
    assert (define.line, define.column, define.end_line, define.end_column) == (1, 1, 3, 17)
    word, header, types = define.items
    assert word == Word("define", 1, 2)
    assert header.items == (Word("domain", 1, 10), Word("blocks", 1, 17))
    assert types.items[0] == Word(":types", 3, 4)
    assert types.items[1] == Word("block", 3, 11)


def test_names_are_lower_cased_as_pddl_is_case_insensitive():
    (node,), _ = read("(ON ?X Table)")
    assert [w.text for w in node.items] == ["on", "?x", "table"]


def test_stray_close_paren_is_reported_where_it_is():
    _, findings = read("(a)\n  (b))\n")
    assert [(f.line, f.column) for f in findings] == [(2, 6)]
    assert "')' closes nothing" in findings[0].message


def test_unclosed_paren_points_at_the_list_indentation_suspects():
    text = (
        "(define (domain d)\n  (:action a\n    :effect (and (p))\n  (:action b\n    :effect (q)))\n"
    )
    _, findings = read(text)
    assert len(findings) == 1
    f = findings[0]
    assert (f.line, f.column) == (2, 3)
    assert "1 '(' never closed" in f.message and "before line 4" in f.message


def test_truncated_file_names_the_innermost_open_list():
    _, findings = read("(a\n  (b (c)")
    assert [(f.line, f.column) for f in findings] == [(2, 3)]
    assert "2 '(' never closed" in findings[0].message


def test_unindented_files_get_no_indentation_guess():
    _, findings = read("(define (domain d)\n(:predicates\n(p)\n(q))\n")
    assert [(f.line, f.column) for f in findings] == [(1, 1)]
    assert "innermost" in findings[0].message


def test_non_ascii_outside_comments_is_an_error_but_fine_in_comments():
    _, findings = read("; café\n(p caf\u00e9)")
    assert [(f.line, f.column) for f in findings] == [(2, 4)]
    assert "non-ASCII" in findings[0].message


def test_too_deep_nesting_is_reported_and_dropped():
    depth = MAX_DEPTH + 50
    nodes, findings = read("(" * depth + ")" * depth)
    assert len(findings) == 1 and "nested deeper" in findings[0].message
    inner, levels = nodes[0], 1
    while inner.items:
        inner, levels = inner.items[0], levels + 1
    assert levels == MAX_DEPTH


def test_lispify_writes_back_and_cuts_long_text():
    (node,), _ = read("(and (on a b) (not (clear c)))")
    assert lispify(node) == "(and (on a b) (not (clear c)))"
    (long,), _ = read("(" + " ".join(f"w{i}" for i in range(100)) + ")")
    assert lispify(long, limit=20).endswith("...)")


_names = st.from_regex(r"[a-z?:][a-z0-9\-]{0,6}", fullmatch=True)
_trees = st.recursive(
    _names.map(lambda t: ("w", t)),
    lambda kids: st.lists(kids, max_size=4).map(lambda items: ("l", items)),
    max_leaves=30,
)


def _write(tree, out: list[str]) -> None:
    kind, value = tree
    if kind == "w":
        out.append(value)
    else:
        out.append("(")
        for i, t in enumerate(value):
            out.append("\n" if i % 2 else " ")
            _write(t, out)
        out.append(")")


def _shape(node):
    if type(node) is Word:
        return ("w", node.text)
    return ("l", [_shape(n) for n in node.items])


@given(st.lists(_trees.filter(lambda t: t[0] == "l"), min_size=1, max_size=3))
@settings(max_examples=200, deadline=None)
def test_reading_written_trees_gives_them_back(trees):
    out: list[str] = []
    for t in trees:
        _write(t, out)
        out.append("\n")
    nodes, findings = read("".join(out))
    assert findings == ()
    assert [_shape(n) for n in nodes] == trees


@given(st.text(alphabet=st.sampled_from(list("()ab ?-;\n\t:\u00e9\x00")), max_size=300))
@settings(max_examples=300, deadline=None)
def test_reader_is_total_and_positions_are_inside_the_text(text):
    nodes, findings = read(text)
    lines = text.split("\n")
    for f in findings:
        assert 1 <= f.line <= len(lines)
    stack = list(nodes)
    while stack:
        n = stack.pop()
        assert 1 <= n.line <= len(lines) and n.column >= 1
        if type(n) is SList:
            stack.extend(n.items)


def test_a_lone_carriage_return_ends_a_line_and_a_comment():
    for eol in ("\n", "\r\n", "\r"):
        text = eol.join(["(define ; a comment (", "  (domain d)", "  ) )"])
        nodes, findings = read(text)
        (define,) = nodes
        assert define.items[1].items[1] == Word("d", 2, 11), repr(eol)
        assert [(f.line, f.column) for f in findings] == [(3, 5)], repr(eol)
