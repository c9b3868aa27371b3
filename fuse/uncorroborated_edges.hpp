// Before the pose graph: a pair whose own figures doubt it (uncertain) and that no loop of the
// graph's pairs runs through is the only evidence for where the views beyond it are — nothing
// can tell a right one from a fit slid by a centimetre. Such a pair places no view: it is left
// out, and the views beyond it stay unregistered unless another pair places them. An uncertain
// pair in a loop stays: the cycle check and the pose graph judge it against the loop's others.
//
// Measured (daylight, 4 views 90° apart, 3 plants each of sugarcane, maize and pepper in the
// greenhouse and the clutter scene): every uncertain pair of the grasses (44 of their 67 kept
// pairs, 0.04–0.36° / 2.6–9.3 mm off) lay in a triangle of views; the greenhouse peppers' four
// (0.14° / 6.0 mm, 0.51° / 15.1 mm, 0.21° / 9.8 mm, and 0.11° / 4.0 mm) lay in none, and the views
// they placed, up to 9.8 mm off, the report called registered.
#pragma once

#include <vector>

namespace plantrec {

struct Reconstruction;

// Moves the uncertain registered edges of `rec.edges` that are a bridge of the graph (the
// edges the cycle check did not blame, several between the same two views counted as one
// connection: they share no loop) to `rec.rejected`, with the doubt Uncorroborated and a
// warning. Given edges and edges called ok stay. Returns how many were moved.
int leaveOutUncorroboratedEdges(Reconstruction& rec);

// The bridges among `edges` (view pairs, source and target): the edges whose two views no other
// path of `edges` joins; parallel edges are each a bridge when their two views have no other path.
std::vector<bool> bridgeEdges(const std::vector<std::pair<int, int>>& edges);

}  // namespace plantrec
