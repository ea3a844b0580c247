// Bindings for core/stratview/io: plain-text datasets (VGG multi-view).
#include "common.h"
#include "stratview/io/vgg.h"

namespace stratview::python {

void BindIo(py::module_& m) {
  using namespace pybind11::literals;
  py::class_<VggDataset>(m, "VggDataset",
                         "A VGG multi-view dataset (cameras, corners, tracks, p3d).")
      .def_readonly("view_names", &VggDataset::view_names)
      .def_readonly("cameras", &VggDataset::cameras)
      .def_property_readonly("corners",
                             [](const VggDataset& d) {
                               std::vector<Eigen::MatrixXd> out;
                               for (const auto& c : d.corners) {
                                 Eigen::MatrixXd m(static_cast<Eigen::Index>(c.size()), 2);
                                 for (size_t i = 0; i < c.size(); ++i) m.row(i) = c[i].transpose();
                                 out.push_back(m);
                               }
                               return out;
                             })
      .def_property_readonly(
          "tracks",
          [](const VggDataset& d) {
            Eigen::MatrixXi t(static_cast<Eigen::Index>(d.tracks.size()),
                              static_cast<Eigen::Index>(d.cameras.size()));
            for (size_t p = 0; p < d.tracks.size(); ++p)
              for (size_t v = 0; v < d.tracks[p].size(); ++v) t(p, v) = d.tracks[p][v];
            return t;
          },
          "(P, V) corner index per view, −1 where unseen")
      .def_property_readonly("points", [](const VggDataset& d) { return ToRows(d.points); })
      .def_property_readonly(
          "lines",
          [](const VggDataset& d) {
            std::vector<Eigen::MatrixXd> out;
            for (const auto& v : d.lines) out.push_back(ToRows(v));
            return out;
          },
          "per view, (L, 4) segments x0 y0 x1 y1")
      .def_property_readonly(
          "line_tracks",
          [](const VggDataset& d) {
            Eigen::MatrixXi t(static_cast<Eigen::Index>(d.line_tracks.size()),
                              static_cast<Eigen::Index>(d.cameras.size()));
            for (size_t p = 0; p < d.line_tracks.size(); ++p)
              for (size_t v = 0; v < d.line_tracks[p].size(); ++v) t(p, v) = d.line_tracks[p][v];
            return t;
          },
          "(L, V) line index per view, −1 where unseen")
      .def_property_readonly(
          "segments3d",
          [](const VggDataset& d) {
            Eigen::MatrixXd m(static_cast<Eigen::Index>(d.segments3d.size()), 6);
            for (size_t i = 0; i < d.segments3d.size(); ++i)
              m.row(static_cast<Eigen::Index>(i)) << d.segments3d[i].first.transpose(),
                  d.segments3d[i].second.transpose();
            return m;
          },
          "(L, 6) l3d segments");
  m.def("load_vgg_dataset", &LoadVggDataset, "dir"_a,
        "Load a VGG multi-view folder (NNN.P, NNN.corners, nview-corners, p3d; NNN.lines, "
        "nview-lines, l3d).");
}

}  // namespace stratview::python
