# A two-method study on the shipped sample pair (tests/experiments/test_experiments_study.cc).
name: sample
datasets:
  - {name: sample, type: list, path: sample_pairs.txt, images: ../../../data/sample/tum_fr3}
methods:
  - {matcher: sift}
  - {matcher: dis, mask: sift}
