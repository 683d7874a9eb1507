//! Maya ASCII scenes (.ma): lexer, statements, lossless document, scene model.
