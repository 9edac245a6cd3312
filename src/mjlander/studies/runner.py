"""Running a study's chunks: each chunk's records added as it finishes (appended to runs.csv:
mjlander.studies.records.RunsLog), a progress bar, and a signal (mjlander.core.interrupt) that
stops it with every run that had ended kept."""

from __future__ import annotations

from pathlib import Path

from mjlander.core import interrupt
from mjlander.core.files import Progress
from mjlander.studies.executor import run_chunk
from mjlander.studies.records import RunsLog


def collect(executor, payloads, records: list[dict], total, out: Path, label: str,
             progress=True) -> tuple[list, bool]:
    """Run the payloads, adding their records to records (each chunk's appended to runs.csv as
    it ends); a signal (mjlander.core.interrupt) stops it with every run that had ended kept."""
    log = RunsLog(out / "runs.csv", records)
    records = log.records
    bar = Progress(label, None if progress else False)
    interrupted = False
    ok = sum(bool(r["success"]) for r in records)
    with interrupt.graceful():
        try:
            for recs in executor.map(run_chunk, payloads):
                if not recs:
                    continue
                log.append(recs)
                ok += sum(bool(r["success"]) for r in recs)
                bar(len(records), total,
                    f"{len(records)}/{total} runs, success {ok}/{len(records)}")
        except KeyboardInterrupt:   # a second signal: the workers were stopped at once
            interrupted = True
    # in run order: summaries do not depend on the order chunks finished in
    records.sort(key=lambda r: r["index"])
    return records, interrupted or interrupt.requested()
