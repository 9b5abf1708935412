# The documentation site: the pages of docs/ and an API reference generated from the
# docstrings (mkdocstrings, numpy style). `make docs` builds it into site/ with --strict.
site_name: railstab
site_description: Hunting stability of railway vehicles — linear, nonlinear and quasilinear methods
docs_dir: docs
site_dir: site
theme:
  name: mkdocs
exclude_docs: |
  hooks/
hooks:
  - docs/hooks/sphinx_roles.py
validation:
  omitted_files: info
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Guide:
      - Contact mechanics: contact.md
      - Contact geometry: geometry.md
      - Vehicle model and the linear method: vehicle.md
      - Nonlinear method: nonlinear.md
      - Quasilinear method: quasilinear.md
      - Curves: curving.md
      - Track irregularities: track.md
      - Suspension elements: suspension.md
      - Studies: studies.md
      - Plotting results: plotting.md
      - Results and their status: results.md
      - Testing: testing.md
      - Reliability: reliability.md
      - Architecture: architecture.md
  - Validation:
      - External comparisons: validation.md
      - The seed paper's bogie: alonso_gimenez.md
      - Real geometry: validation_real.md
  - API reference:
      - Overview: api/index.md
      - railstab: api/railstab.md
      - analysis: api/analysis.md
      - analysis.linear: api/linear.md
      - analysis.nonlinear: api/nonlinear.md
      - analysis.quasilinear: api/quasilinear.md
      - contact: api/contact.md
      - geometry: api/geometry.md
      - vehicle: api/vehicle.md
      - vehicle.elements: api/elements.md
      - track: api/track.md
      - studies: api/studies.md
      - numerics: api/numerics.md
      - validation: api/validation.md
      - plots: api/plots.md
      - report: api/report.md
      - io and units: api/io.md
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 1
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: false
            merge_init_into_class: true
            separate_signature: true
            show_signature_annotations: true
            signature_crossrefs: false
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
