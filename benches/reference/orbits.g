# The reference side of benches/reference/orbits.sh (run through that script, not by
# hand): one representative per orbit of every colouring f: {1..10} -> {0..m-1} under
# the rotation group of the thesis' square prism (order 8, acting by f |-> f o pi),
# counted, timed inside GAP (startup and group construction excluded).
#
# Input:  ORBITS_COLOURS (number of colours m, bound by the caller with gap -c).
#         ORBITS_VARIANTS (optional list of variant names; all of them by default).
# Output: one line per variant
#           gap variant=<name> colours=<m> orbits=<count> wall_ns=<int> cpu_ms=<int>
#         (wall: NanosecondsSinceEpoch(); cpu: Runtime(), GAP's user CPU time in ms)
#         and exits non-zero if a count differs from Burnside's count.
#
# A colouring is a plain list [f(1), ..., f(10)] of integers in [0..m-1], visited in
# lexicographic order by IteratorOfCartesianProduct (the odometer GAP provides; no
# list of all m^10 colourings is built, except in the "orbitsdomain" variant).
# GAP compares lists lexicographically, so "f is the least element of its orbit" is
# ForAll(G, g -> image(f, g) >= f); the colourings passing it are collected in a list
# (the representatives, in increasing order), and the count is its length.  Variants:
#
#   forall_permuted   ForAll(els, g -> Permuted(f, g) >= f), els := AsList(G) computed
#                     once.  Permuted(f, g)[i^g] = f[i], i.e. Permuted(f, g) = f o g^-1;
#                     as g runs over the whole group this tests the same set of images
#                     as f o g.  The headline GAP figure: brute-force canonicity test,
#                     each colouring against up to all 8 elements, stopping at the
#                     first smaller image.
#   forall_group      The same with ForAll(G, ...) over the group object itself
#                     (GAP enumerates the group's elements on every call).
#   forall_sublist    ForAll(imgs, L -> f{L} >= f) with imgs := List(els, g ->
#                     ListPerm(g, 10)); f{L} = [f(L[1]), ..., f(L[10])] = f o g exactly,
#                     built by a kernel sublist operation.
#   orbitsdomain      GAP-native orbit computation: OrbitsDomain(G, Tuples([0..m-1], 10),
#                     Permuted), then the Minimum of each orbit: GAP's orbit algorithm
#                     over an explicit domain.  Materialises all m^10 colourings
#                     (peak resident memory about 2.7 GB for m = 5).

SetPrintFormattingStatus("*stdout*", false);
ORBITS_G := Group(PermList([3,4,5,6,7,8,1,2,9,10]), PermList([2,1,8,7,6,5,4,3,10,9]));;
if Size(ORBITS_G) <> 8 then
  Print("orbits.g: the prism group should have order 8, got ", Size(ORBITS_G), "\n");
  QuitGap(1);
fi;
if not IsBound(ORBITS_COLOURS) then
  Print("orbits.g: bind ORBITS_COLOURS first\n");
  QuitGap(1);
fi;
if not IsBound(ORBITS_VARIANTS) then
  ORBITS_VARIANTS := ["forall_permuted", "forall_group", "forall_sublist", "orbitsdomain"];
fi;

# Burnside's lemma: the number of orbits is the mean over G of m^(number of cycles).
ORBITS_EXPECTED := Sum(AsList(ORBITS_G),
  g -> ORBITS_COLOURS ^ Length(CycleLengths(g, [1..10]))) / Size(ORBITS_G);;

OrbitsRun := function(variant, m)
  local G, els, imgs, n, f, t, r, D, orbs, reps, wall, cpu;
  G := ORBITS_G;
  els := AsList(G);
  imgs := List(els, g -> ListPerm(g, 10));
  GASMAN("collect");
  t := NanosecondsSinceEpoch();
  r := Runtime();
  reps := [];
  if variant = "forall_permuted" then
    for f in IteratorOfCartesianProduct(List([1..10], i -> [0..m-1])) do
      if ForAll(els, g -> Permuted(f, g) >= f) then Add(reps, f); fi;
    od;
  elif variant = "forall_group" then
    for f in IteratorOfCartesianProduct(List([1..10], i -> [0..m-1])) do
      if ForAll(G, g -> Permuted(f, g) >= f) then Add(reps, f); fi;
    od;
  elif variant = "forall_sublist" then
    for f in IteratorOfCartesianProduct(List([1..10], i -> [0..m-1])) do
      if ForAll(imgs, L -> f{L} >= f) then Add(reps, f); fi;
    od;
  elif variant = "orbitsdomain" then
    D := Tuples([0..m-1], 10);
    orbs := OrbitsDomain(G, D, Permuted);
    reps := List(orbs, Minimum);
  else
    Print("orbits.g: unknown variant ", variant, "\n");
    QuitGap(1);
  fi;
  n := Length(reps);
  wall := NanosecondsSinceEpoch() - t;
  cpu := Runtime() - r;
  Print("gap variant=", variant, " colours=", m, " orbits=", n,
        " wall_ns=", wall, " cpu_ms=", cpu, "\n");
  if n <> ORBITS_EXPECTED then
    Print("orbits.g: expected ", ORBITS_EXPECTED, " orbits (Burnside), got ", n, "\n");
    QuitGap(1);
  fi;
end;;

for v in ORBITS_VARIANTS do
  OrbitsRun(v, ORBITS_COLOURS);
od;
QuitGap(0);
