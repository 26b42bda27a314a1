format: jb-book
root: chapters/intro
parts:
  - caption: Chapters
    chapters:
      - file: chapters/ch3_assessment
      - file: chapters/ch4_model
  - caption: Reproduction
    chapters:
      - file: chapters/scorecard
      - file: chapters/errata
