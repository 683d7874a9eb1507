//! The scene over a Maya ASCII document ([`crate::ascii`]): the loader that walks the
//! document's statements and feeds the model builder (`load`).

pub(crate) mod load;
