#!/usr/bin/env python3
"""Writes the sources of an A/B build of `kousen trace` (used by bench/kernel_ab.sh).

  kernel_ab.py TREE VARIANT

TREE is a copy of the sources; its src/kousen/accel/bvh8.cpp is the present traversal (A).
VARIANT is another version of that file (B). B's helpers (the file's anonymous namespace) and
its Bvh8::intersect and Bvh8::occluded go into TREE's bvh8.cpp, in a namespace of their own, as
free functions on the same node and packet arrays; A's two functions hand over to them when
kousen::g_abVariant is set. TREE's `kousen trace` then sets it on every other repetition and
prints both variants' times. B may change how the tree is traversed, not how it is built or laid
out: B's constructor, collapse and fill are not used.
"""
import sys

HELPERS_BEGIN, HELPERS_END = "namespace {\n", "}  // namespace\n"
INTERSECT = "std::optional<ShapeHit> Bvh8::intersect(const Ray& ray) const {\n"
OCCLUDED = "bool Bvh8::occluded(const Ray& ray) const {\n"
CONSTRUCTOR = "Bvh8::Bvh8(const TriangleMesh& mesh"
ARGS = "const Node* nodesArray, const Packet* packetsArray, bool emptyTree, const Ray& ray"
CALL = "nodes_.data(), packets_.data(), nodes_.empty(), ray"
REPS_LOOP = """      for (int rep = 0; rep < o.reps; ++rep) {
        const auto start = std::chrono::steady_clock::now();
        traceBatch(mesh, rays, o.occluded, 0, hits);
        times.push_back(secondsSince(start));
      }"""
REPS_AB = """      // A/B build (bench/kernel_ab.sh): odd repetitions run the variant.
      std::vector<double> variantTimes[2];
      for (int rep = 0; rep < o.reps; ++rep) {
        g_abVariant = rep & 1;
        const auto start = std::chrono::steady_clock::now();
        traceBatch(mesh, rays, o.occluded, 0, hits);
        times.push_back(secondsSince(start));
        if (rep >= 2) variantTimes[rep & 1].push_back(times.back() / double(rays.size()) * 1e9);
      }
      g_abVariant = 0;
      double best[2], median[2];
      for (int v = 0; v < 2; ++v) {
        std::sort(variantTimes[v].begin(), variantTimes[v].end());
        best[v] = variantTimes[v].front();
        median[v] = variantTimes[v][variantTimes[v].size() / 2];
      }
      std::fprintf(stderr, "AB ns/ray: A min %.1f med %.1f | B min %.1f med %.1f | B/A min %.3f med %.3f\\n",
                   best[0], median[0], best[1], median[1], best[1] / best[0], median[1] / median[0]);"""


def section(text, begin, end, start=0):
    i = text.index(begin, start) + len(begin)
    return text[i:text.index(end, i)]


def function_body(text, signature):
    i = text.index(signature) + len(signature)
    return text[i:text.index("\n}\n", i) + 3]


def on_arrays(body):
    return (body.replace("nodes_.empty()", "emptyTree")
            .replace("nodes_.data()", "nodesArray")
            .replace("packets_.data()", "packetsArray"))


def main():
    tree, variant_path = sys.argv[1:3]
    bvh8_path = f"{tree}/src/kousen/accel/bvh8.cpp"
    trace_path = f"{tree}/apps/kousen/trace_command.cpp"
    a = open(bvh8_path).read()
    b = open(variant_path).read()
    for path, text, anchors in ((bvh8_path, a, (INTERSECT, OCCLUDED, CONSTRUCTOR)),
                                (variant_path, b, (INTERSECT, OCCLUDED))):
        for anchor in anchors:
            if anchor not in text or HELPERS_BEGIN not in text:
                sys.exit(f"kernel_ab.py: {path} has no '{anchor.strip()}' (or no anonymous "
                         "namespace); the variant must be a version of bvh8.cpp")
    # Both sides are copies in namespaces of their own, so that neither is favoured by being the
    # original: the member functions only choose one.
    def copy(name, text):
        return (f"namespace {name} {{\nusing Node = Bvh8::Node;\nusing Packet = Bvh8::Packet;\n" +
                section(text, HELPERS_BEGIN, HELPERS_END) +
                f"\n[[gnu::noinline]] std::optional<ShapeHit> intersect({ARGS}) {{\n" +
                on_arrays(function_body(text, INTERSECT)) +
                f"\n[[gnu::noinline]] bool occluded({ARGS}) {{\n" +
                on_arrays(function_body(text, OCCLUDED)) + f"}}  // namespace {name}\n\n")
    a = a.replace(CONSTRUCTOR, copy("aa", a) + copy("ab", b) + "int g_abVariant = 0;\n\n" +
                  CONSTRUCTOR, 1)
    for signature, name in ((INTERSECT, "intersect"), (OCCLUDED, "occluded")):
        a = a.replace(signature, signature + f"  return g_abVariant ? ab::{name}({CALL}) : "
                      f"aa::{name}({CALL});\n", 1)
    open(bvh8_path, "w").write(a)

    t = open(trace_path).read()
    if REPS_LOOP not in t:
        sys.exit("kernel_ab.py: the repetition loop of trace_command.cpp changed; update REPS_LOOP")
    t = t.replace(REPS_LOOP, REPS_AB, 1).replace("namespace kousen {\n",
                                                 "namespace kousen {\n\nextern int g_abVariant;\n", 1)
    open(trace_path, "w").write(t)


if __name__ == "__main__":
    main()
