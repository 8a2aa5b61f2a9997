# The alias bomb with one key misspelt (a fuzzer's find): the count must not skip it.
version: 1
image: {width: 32, height: 24}
camera: {position: [0, 0, 5], look_at: [0, 0, 0]}
lights: [{type: point, position: [2, 3, 5]}]
objects:
  - &a0 {type: sphere}
  - &a1 {type: group, children: [*a0, *a0]}
  - &a2 {type: group, children: [*a1, *a1]}
  - &a3 {type: group, children: [*a2, *a2]}
  - &a4 {type: group, children: [*a3, *a3]}
  - &a5 {type: group, children: [*a4, *a4]}
  - &a6 {type: group, children: [*a5, *a5]}
  - &a7 {type: group, children: [*a6, *a6]}
  - &a8 {type: group, children: [*a7, *a7]}
  - &a9 {type: group, children: [*a8, *a8]}
  - &a10 {type: group, children: [*a9, *a9]}
  - &a11 {type: group, children: [*a10, *a10]}
  - &a12 {type: group, children: [*a11, *a11]}
  - &a13 {type: group, children: [*a12, *a12]}
  - &a14 {type: group, children: [*a13, *a13]}
  - &a15 {type: group, children: [*a14, *a14]}
  - &a16 {type: group, children: [*a15, *a15]}
  - &a17 {type: group, children: [*a16, *a16]}
  - &a18 {type: group, children: [*a17, *a17]}
  - &a19 {type: group, children: [*a18, *a18]}
  - &a20 {type: group, chiddren: [*a19, *a19]}
  - &a21 {type: group, children: [*a20, *a20]}
  - &a22 {type: group, children: [*a21, *a21]}
  - &a23 {type: group, children: [*a22, *a22]}
  - &a24 {type: group, children: [*a23, *a23]}
  - &a25 {type: group, children: [*a24, *a24]}
  - &a26 {type: group, children: [*a25, *a25]}
  - &a27 {type: group, children: [*a26, *a26]}
  - &a28 {type: group, children: [*a27, *a27]}
  - &a29 {type: group, children: [*a28, *a28]}
  - &a30 {type: group, children: [*a29, *a29]}
