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
  - Using Staples:
      - Running and scenes: running.md
      - Scene keys: scenes.md
      - Outputs: outputs.md
      - Resume and output safety: output-safety.md
      - Rendering: rendering.md
      - Viewer: viewer.md
      - Viewer reference: viewer-reference.md
      - Sweep files: sweeps.md
      - Clusters: clusters.md
      - Python: python.md
      - Browser edition: web.md
  - The science:
      - Physics: physics.md
      - Measurements: measurements.md
      - The paper at its own scale: paper.md
      - Figures: figures/README.md
      - Validation: validation.md
      - Accuracy: accuracy.md
      - Ensemble test: accuracy/ensemble.md
  - The code:
      - Design: design.md
      - Performance: performance.md
      - Threads on a shared machine: performance-threads.md
