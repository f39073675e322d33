"""Timeline reports of one run's event trace: text, perfetto, vcd, csv, html (see each module)."""
from __future__ import annotations

from . import csvfmt, html, model, perfetto, text, vcd

FORMATS = ("text", "perfetto", "vcd", "csv", "html")
EXTENSIONS = {".txt": "text", ".json": "perfetto", ".vcd": "vcd", ".csv": "csv", ".html": "html",
              ".htm": "html"}


def tloss_description(meta: dict | None) -> dict | None:
    """The stolen-time model's description in a trace header (``checker.tloss``), if ``meta`` is one."""
    section = (meta or {}).get("checker")
    desc = section.get("tloss") if isinstance(section, dict) else None
    return desc if isinstance(desc, dict) else None


def render(fmt: str, records, t_from: int | None = None, t_to: int | None = None,
           meta: dict | None = None, tloss: dict | None = None) -> str:
    """The report of `records` (executive.trace tuples) in format `fmt`, between ticks.

    ``meta``: the run's description shown in the report; when it is the trace header (``tloss run
    --trace``), its ``checker.tloss`` gives the exact stolen-time model (bursts drawn as bursts);
    ``tloss``: that description given on its own (tloss.recording.describe_tloss), which wins."""
    if fmt == "csv":
        return csvfmt.render(records, t_from, t_to)
    tl = model.build(records, t_from, t_to, tloss=tloss or tloss_description(meta))
    if fmt == "text":
        title = " / ".join(str(meta[k]) for k in ("scenario", "program") if meta and meta.get(k))
        if meta and meta.get("tloss_words"):
            title += f", {meta['tloss_words']}"
        elif meta and meta.get("tloss_percent") is not None:
            title += f", TLOSS {meta['tloss_percent']} %"
        return text.render(tl, title=title)
    if fmt == "perfetto":
        return perfetto.render(tl, meta)
    if fmt == "vcd":
        return vcd.render(tl, meta)
    if fmt == "html":
        return html.render(tl, meta)
    raise ValueError(f"unknown timeline format {fmt!r}")
