# The smds guide: `mkdocs build --strict` writes it to site/ (git-ignored); `mkdocs serve` shows it
# while you edit. .ci/run builds it with warnings as errors.
site_name: smds guide
site_description: Fuzzy safety-margin derivation for grip-force control (Islek & Ozdemir 2021)
docs_dir: docs
site_dir: site
theme:
  name: readthedocs
  navigation_depth: 3
nav:
  - Home: index.md
  - Commands: commands.md
  - Methods: methods.md
  - File formats: formats.md
  - Trial logs: trials.md
  - Your own rig: rigs.md
  - The designed SMDS: design.md
  - The benchmark: benchmark.md
  - Precision and speed: precision.md
  - Robustness: robustness.md
  - Library: library.md
  - Development: development.md
exclude_docs: |
  _hooks/
hooks:
  - docs/_hooks/repository_images.py
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn
