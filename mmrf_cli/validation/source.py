"""A file to validate: read once, parsed on demand, its domain signature computed once."""

from __future__ import annotations

from pathlib import Path

from mmrf_cli.pddl.parser import Parsed, parse
from mmrf_cli.pddl.signature import Signature


class Source:
    """A file read once, parsed on demand."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.text: str | None = None
        self.problem = ""  # why it could not be read, if it could not
        self._parsed: Parsed | None = None
        self._signature: Signature | None = None
        try:
            data = path.read_bytes()
        except OSError as e:
            self.problem = f"cannot be read: {e.strerror or e}"
            return
        if b"\0" in data:
            self.problem = "not a text file (binary data); expected PDDL text"
        elif not data.strip():
            self.problem = "empty file; expected (define (domain NAME) ...) or a problem"
        else:
            try:
                self.text = data.decode("utf-8")
            except UnicodeDecodeError:
                self.text = data.decode("latin-1")

    @property
    def parsed(self) -> Parsed:
        """The parse of the text (of "" when it could not be read)."""
        if self._parsed is None:
            self._parsed = parse(self.text or "", self.path)
        return self._parsed

    @property
    def signature(self) -> Signature:
        """The domain's signature; only for a parsed domain."""
        if self._signature is None:
            assert self.parsed.domain is not None
            self._signature = Signature.of(self.parsed.domain)
        return self._signature
