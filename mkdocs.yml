# The user documentation under docs/: `mkdocs build --strict` (from the project's venv,
# tools/setup-python.sh) fails on a broken link between the pages; .ci/run runs it.
site_name: Staples
site_description: Simulator and renderer of U-shaped particles jamming in two dimensions
docs_dir: docs
strict: true
theme:
  name: mkdocs
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Running and scenes: running.md
  - Scene keys: scenes.md
  - Outputs: outputs.md
  - Resume and output safety: output-safety.md
  - Rendering: rendering.md
  - Viewer:
      - viewer.md
      - Reference: viewer-reference.md
  - Measurements: measurements.md
  - Python: python.md
  - Sweep files: sweeps.md
  - Clusters: clusters.md
  - Browser edition: web.md
  - Physics: physics.md
  - Design: design.md
  - Accuracy:
      - accuracy.md
      - Ensemble test: accuracy/ensemble.md
  - Performance: performance.md
  - Validation: validation.md
  - The paper's measurements: paper.md
  - Figures: figures/README.md
