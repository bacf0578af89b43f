#!/usr/bin/env python3
"""Reads a SmartBody speech file (.bml beside a WAV) the way SmartBody's audio-file voice does
(SOURCE.md): prints JSON {"visemes": [[name, weight, time], ...], "syncs": {"sp1:T0": t, ...},
"audio": file ref, "problems": [...]}. A problem is what SmartBody would read silently wrong: an
attribute missing or not a number (atof gives 0), a time out of order."""
import json
import sys
import xml.dom.minidom


def number(element, name, problems):
    text = element.getAttribute(name)
    try:
        return float(text)
    except ValueError:
        problems.append(f"<{element.tagName}> {name}={text!r} is not a number (SmartBody reads 0)")
        return 0.0


def read(path):
    doc = xml.dom.minidom.parse(path)
    root = doc.documentElement
    problems = []
    if root.tagName != "bml":
        problems.append(f"the document element is <{root.tagName}>, not <bml>")
    visemes = []
    last_end = None
    for lips in root.getElementsByTagName("lips"):
        name = lips.getAttribute("viseme")
        if not name:
            problems.append("<lips> without a viseme")
        start, end = number(lips, "start", problems), number(lips, "end", problems)
        weight = number(lips, "articulation", problems)
        for extra in ("ready", "relax"):
            number(lips, extra, problems)
        if end < start:
            problems.append(f"<lips viseme={name!r}> ends at {end} before it starts at {start}")
        if last_end is not None and start < last_end - 1e-9:
            problems.append(f"<lips viseme={name!r}> starts at {start}, before the previous one ends at {last_end}")
        last_end = end
        visemes.append([name, weight, start])
        visemes.append([name, 0.0, end])
    speeches = root.getElementsByTagName("speech")
    speech_id = speeches[0].getAttribute("id") if speeches else ""
    syncs = {}
    for sync in root.getElementsByTagName("sync"):
        syncs[f"{speech_id}:{sync.getAttribute('id')}"] = number(sync, "time", problems)
    files = root.getElementsByTagName("file")
    audio = files[0].getAttribute("ref") if files else None
    return {"visemes": visemes, "syncs": syncs, "audio": audio, "problems": problems}


if __name__ == "__main__":
    json.dump(read(sys.argv[1]), sys.stdout, indent=1)
    sys.stdout.write("\n")
