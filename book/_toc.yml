# Table of contents (Jupyter Book 1, sphinx-external-toc format).
# Chapter notebooks are book/NN_name.ipynb; jupyter-book builds their
# copies in build/book/ (noxfile.py, session `book`).
# Only the part "Chapters" is numbered, so chapter NN is chapter NN in the sidebar, its
# figures read "Figure NN.k" and its equations "(NN.k)"; a new chapter goes at the end
# of that part's list, in file order.
format: jb-book
root: intro
parts:
  - caption: Before the chapters
    chapters:
      - file: conventions
  - caption: Chapters
    numbered: true
    chapters:
      - file: 01_four_bar_connection
      - file: 02_f_contours
      - file: 03_panels
      - file: 04_trot
      - file: 05_control_knobs
      - file: 06_anisotropy
      - file: 07_steering
      - file: 08_reproduction_audit
      - file: 09_gaits_and_bodies
      - file: 10_planning
  - caption: Reference
    chapters:
      - file: api
        sections:
          - file: api_mechanics
          - file: api_curves
          - file: api_gaits
          - file: api_planning
          - file: api_bodies
          - file: api_audit
          - file: api_scenarios
          - file: api_output
          - file: api_plotting
          - file: api_plotting_world
      - file: bibliography
