//! Animation curves: model, tangents, evaluation, `.anim` and `.mov` files.
