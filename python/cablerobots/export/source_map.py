"""Where a construct of the flat model came from: rumoca's spans (a source hash, byte offsets)
mapped back to ``file:line`` of the user's files, for every refusal's message. A module of its
own because the front end and the passes it runs (inner/outer, streams) all read it."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class SourceMap:
    """Maps rumoca spans (source hash, byte offsets) to ``path:line`` in the user's files."""

    files: dict[Path, str]  # original path -> text
    by_hash: dict[int, Path] = field(default_factory=dict)

    def file_of(self, span: dict, hint: str | None = None) -> Path | None:
        """The user's file a span lies in, where it is known."""
        return self._file(span, hint) if isinstance(span, dict) and "start" in span else None

    def _file(self, span: dict, hint: str | None = None) -> Path | None:
        source = span.get("source")
        path = self.by_hash.get(source) if isinstance(source, int) else None
        if path is None and len(self.files) == 1:
            path = next(iter(self.files))  # a single file: every span is in it
        return path or self._guess(span, hint)

    def locate(self, span: dict | None, hint: str | None = None) -> str:
        """``file:line`` of a span, or ``'?'`` where rumoca gave none.

        ``hint`` (an identifier that must occur in the spanned text) resolves spans whose
        source hash no token of the flat model named.
        """
        if not isinstance(span, dict) or "start" not in span:
            return "?"
        path = self._file(span, hint)
        if path is None:
            return "?"
        text = self.files[path]
        line = text.count("\n", 0, min(span["start"], len(text))) + 1
        return f"{path.name}:{line}"

    def text(self, span: dict | None) -> str | None:
        """The source text a span covers, where its file is known."""
        if not isinstance(span, dict):
            return None
        path = self._file(span)
        if path is None:
            return None
        return self.files[path][span["start"]:span["end"]]

    def preceding(self, span: dict | None, limit: int = 200) -> str | None:
        """Up to ``limit`` characters of source text just before a span."""
        if not isinstance(span, dict) or "start" not in span:
            return None
        path = self._file(span)
        if path is None:
            return None
        return self.files[path][max(0, span["start"] - limit):span["start"]]

    def following(self, span: dict | None, limit: int = 20000) -> str | None:
        """Up to ``limit`` characters of source text just after a span."""
        if not isinstance(span, dict) or "end" not in span:
            return None
        path = self._file(span)
        if path is None:
            return None
        return self.files[path][span["end"]:span["end"] + limit]

    def _guess(self, span: dict, hint: str | None) -> Path | None:
        candidates = [p for p, t in self.files.items() if len(t) >= span["end"]]
        if hint:
            key = hint.split(".")[-1].split("[")[0]
            candidates = [p for p in candidates if key in self.files[p][span["start"]:span["end"]]]
        return candidates[0] if len(candidates) == 1 else None
