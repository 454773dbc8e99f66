"""mkdocs hook: images the guide shows from the repository's committed reports.

A page may show a figure committed under ``reports/`` with a link relative to the repository
(``../reports/benchmark/benchmark.png``), which works on a forge's file view; this hook adds
those images to the site at the same relative place, so the built guide shows them too and
``mkdocs build --strict`` checks that each exists.
"""

from __future__ import annotations

from pathlib import Path

from mkdocs.structure.files import File, InclusionLevel

IMAGE_SUFFIXES = {".png", ".svg"}


def on_files(files, config):
    docs = Path(config["docs_dir"])
    reports = docs.parent / "reports"
    for image in sorted(reports.rglob("*")):
        if image.suffix in IMAGE_SUFFIXES and image.is_file():
            src_uri = "../" + image.relative_to(docs.parent).as_posix()
            dest_uri = image.relative_to(docs.parent).as_posix()
            file = File(src_uri, str(docs), config["site_dir"], config["use_directory_urls"], dest_uri=dest_uri)
            file.inclusion = InclusionLevel.INCLUDED
            files.append(file)
    return files
