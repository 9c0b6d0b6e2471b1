//! The integration tests of `sim` as one test binary; each module is one file of this folder.
//! (The closed loop through scenario files is tested in `spacearm-scenario`, the paper's runs in
//! `spacearm-paper`.)

mod planar_description;
