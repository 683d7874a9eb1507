//! Maya IFF images (`FOR4 CIMG`) on top of [`crate::iff`].
