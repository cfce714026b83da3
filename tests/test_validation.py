"""Validating files and folders: the IPC corpus against Fast Downward's verdicts, pairing
problems with domains, plans, scenario files and the report format."""

from __future__ import annotations

import shutil
import textwrap
from pathlib import Path

import pytest
from conftest import DATA
from fd_agreement import agreement_counts, disagreements, load_verdicts

from mmrf_cli.errors import MmrfError
from mmrf_cli.validation.report import format_finding
from mmrf_cli.validation.validator import Validator

BLOCKS = DATA / "pddl" / "mmrf_blocks.pddl"
STACK = DATA / "pddl" / "mmrf_blocks_stack.pddl"


def test_the_ipc_corpus_agrees_with_fast_downward(ipc_corpus):
    """FD-accepted domain+instance pairs are valid; FD-rejected ones are invalid with a
    finding naming FD's reason (the unsupported construct or the error)."""
    verdicts = load_verdicts()
    report = Validator().validate([ipc_corpus])
    files = [r.to_dict() for r in report.files]
    wrong = disagreements(verdicts, files)
    assert not wrong, f"{len(wrong)} domains disagree with Fast Downward:\n" + "\n".join(wrong)
    counts = agreement_counts(verdicts, files)
    assert counts["accepted"] >= 140 and counts["rejected"] >= 130, counts


def test_the_five_corpus_domains_without_instance_are_still_checked(ipc_corpus):
    verdicts = load_verdicts()
    lonely = [k for k, v in verdicts.items() if v["accepted"] is None]
    assert len(lonely) == 5
    report = Validator().validate([ipc_corpus / k for k in lonely])
    assert [r.kind for r in report.files] == ["domain"] * 5
    assert report.valid


def _layout(tmp_path: Path) -> Path:
    folder = tmp_path / "ipc" / "blocks"
    folder.mkdir(parents=True)
    shutil.copy(BLOCKS, folder / "domain.pddl")
    shutil.copy(STACK, folder / "instance-1.pddl")
    broken = STACK.read_text().replace("(on-table blue)", "(on-table purple)")
    (folder / "instance-2.pddl").write_text(broken)
    return folder


def test_a_problem_beside_a_domain_is_checked_against_it(tmp_path):
    folder = _layout(tmp_path)
    report = Validator().validate([tmp_path])
    kinds = {r.path.name: (r.kind, r.valid, r.against) for r in report.files}
    assert kinds["domain.pddl"] == ("domain", True, None)
    assert kinds["instance-1.pddl"] == ("problem", True, folder / "domain.pddl")
    assert kinds["instance-2.pddl"][:2] == ("problem", False)
    bad = next(r for r in report.files if r.path.name == "instance-2.pddl")
    (finding,) = [f for f in bad.findings if f.severity == "error"]
    assert finding.line == 6 and "undefined object 'purple'" in finding.message


def test_a_problem_alone_finds_the_domain_in_its_folder(tmp_path):
    folder = _layout(tmp_path)
    report = Validator().validate([folder / "instance-2.pddl"])
    (only,) = report.files
    assert only.against == folder / "domain.pddl" and not only.valid


def test_a_problem_without_domain_gets_a_note(tmp_path):
    lone = tmp_path / "p.pddl"
    lone.write_text(STACK.read_text())
    (only,) = Validator().validate([lone]).files
    assert only.valid and [f.code for f in only.findings] == ["no-domain"]


def test_several_domains_in_a_folder_pair_by_domain_name(tmp_path):
    shutil.copy(BLOCKS, tmp_path / "a.pddl")
    other = BLOCKS.read_text().replace("(domain mmrf-blocks)", "(domain other)")
    (tmp_path / "b.pddl").write_text(other)
    shutil.copy(STACK, tmp_path / "p.pddl")
    report = Validator().validate([tmp_path])
    problem = next(r for r in report.files if r.kind == "problem")
    assert problem.against == tmp_path / "a.pddl"


def test_kind_comes_from_content_not_name(tmp_path):
    (tmp_path / "instance.pddl").write_text(BLOCKS.read_text())
    (tmp_path / "notes.pddl").write_text("just words\n")
    report = Validator().validate([tmp_path])
    assert {r.path.name: r.kind for r in report.files} == {
        "instance.pddl": "domain",
        "notes.pddl": "unknown",
    }
    assert not report.valid


def test_problem_and_plan_options(tmp_path):
    plan = tmp_path / "sas_plan"
    plan.write_text("(move_free green)\n(pick green)\n(pick red)\n")
    report = Validator().validate([BLOCKS], STACK, plan)
    assert [r.kind for r in report.files] == ["domain", "problem", "plan"]
    (finding,) = report.files[2].findings
    assert format_finding(finding) == (
        f"{plan}:3:1: error: step 3 (pick red): precondition (hand-empty) is false"
    )


def test_a_plan_is_not_replayed_against_a_broken_problem(tmp_path):
    problem = tmp_path / "p.pddl"
    problem.write_text(STACK.read_text().replace("(on-table blue)", "(on-tabel blue)"))
    plan = tmp_path / "sas_plan"
    plan.write_text("(move_free green)\n")
    report = Validator().validate([BLOCKS], problem, plan)
    assert [f.code for f in report.files[2].findings] == ["not-replayed"]


def test_misuse_raises(tmp_path):
    with pytest.raises(MmrfError, match="--plan needs --problem"):
        Validator().validate([BLOCKS], None, tmp_path / "plan")
    with pytest.raises(MmrfError, match="exactly one domain"):
        Validator().validate([BLOCKS, BLOCKS], STACK)
    with pytest.raises(MmrfError, match="is not a domain"):
        Validator().validate([STACK], STACK)


def test_json_form_of_a_report():
    data = Validator().validate([BLOCKS]).to_dict()
    assert data["valid"] is True
    (entry,) = data["files"]
    assert set(entry) == {"path", "kind", "valid", "findings", "readiness"}
    assert entry["readiness"]["ready"] is True


def _scenario(tmp_path: Path, domain: Path, goal: str) -> Path:
    path = tmp_path / "scene.yaml"
    path.write_text(
        textwrap.dedent(f"""\
        name: scene
        domain: {domain}
        blocks:
          red:   {{size: 0.05, color: red, position: [0.50, -0.20]}}
          green: {{size: 0.05, color: green, position: [0.40, 0.15]}}
        regions:
          left: {{center: [0.45, 0.35], size: [0.20, 0.20]}}
        goal:
          - on green red
        {goal}
        """)
    )
    return path


def test_a_scenario_with_a_matching_domain_is_valid(tmp_path):
    (report,) = Validator().validate([_scenario(tmp_path, BLOCKS, "  - in red left")]).files
    assert report.kind == "scenario" and report.valid, report.findings


def test_a_scenario_goal_predicate_missing_from_its_domain_names_the_goal_line(tmp_path):
    domain = tmp_path / "no_in.pddl"
    domain.write_text(BLOCKS.read_text().replace("(in ", "(inside "))
    (report,) = Validator().validate([_scenario(tmp_path, domain, "  - in red left")]).files
    (finding,) = report.findings
    assert (finding.line, finding.key, finding.code) == (10, "goal[1]", "undefined-predicate")
    assert "'in'" in finding.message and "inside" in finding.message


def test_a_scenario_goal_with_the_wrong_arity_for_its_domain(tmp_path):
    domain = tmp_path / "on3.pddl"
    domain.write_text("(define (domain on3)\n  (:predicates (on ?a ?b ?c)))\n")
    (report,) = Validator().validate([_scenario(tmp_path, domain, "")]).files
    (finding,) = [f for f in report.findings if f.code == "arity"]
    assert (
        finding.line == 9
        and "takes 3 arguments" in finding.message
        and "(line 2)" in finding.message
    )


def test_scenario_loader_findings_are_reported(tmp_path):
    path = _scenario(tmp_path, BLOCKS, "  - on purple red")
    (report,) = Validator().validate([path]).files
    assert not report.valid
    assert any(f.line == 10 and "purple" in f.message for f in report.findings)


def test_a_scenario_whose_domain_has_errors(tmp_path):
    domain = tmp_path / "broken.pddl"
    domain.write_text(BLOCKS.read_text().replace("(:types", "(:typez"))
    (report,) = Validator().validate([_scenario(tmp_path, domain, "")]).files
    (finding,) = report.findings
    assert (finding.line, finding.key, finding.code) == (2, "domain", "bad-domain")


def test_strict_readiness_does_not_stop_checking_the_problems(ipc_corpus):
    report = Validator(strict_mmrf=True).validate([ipc_corpus / "ipc-2000" / "blocks-strips-typed"])
    domain, problem = report.files
    assert not domain.valid and all(f.code.startswith("mmrf-") for f in domain.findings)
    assert problem.valid and problem.findings == ()
