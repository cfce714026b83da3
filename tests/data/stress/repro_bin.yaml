name: repro_bin
description: Three blocks into a bin behind a 17 cm wall; each alone and any two plan (issue 29).
blocks:
  a: {position: [0.40, 0.10]}
  b: {position: [0.52, 0.00]}
  c: {position: [0.36, -0.10]}
obstacles:
  wall: {shape: box, size: [0.26, 0.02, 0.17], position: [0.45, -0.25]}
regions:
  bin: {center: [0.45, -0.35], size: [0.20, 0.16]}
goal: [in a bin, in b bin, in c bin]
