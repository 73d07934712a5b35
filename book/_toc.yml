format: jb-book
root: intro
parts:
  - caption: The method
    chapters:
      - file: force_model
      - file: derivation
      - file: fem
        sections:
          - file: cable
          - file: modes
      - file: flutter
      - file: buffeting
      - file: sensitivity
  - caption: Examples (executed notebooks)
    chapters:
      - file: executed/01_flutter_derivatives
      - file: executed/02_cantilever_airfoil
      - file: executed/03_three_span_cable_stayed
      - file: executed/04_asymmetric_cable_stayed
      - file: executed/05_full_bridge_iabse
      - file: executed/06_in_wind_iabse
      - file: executed/07_sensitivity
      - file: executed/08_buffeting
      - file: executed/99_summary
  - caption: Using it
    chapters:
      - file: running
      - file: performance
