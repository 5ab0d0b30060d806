//! The examples' cores, tested in one binary: each module checks one example's claims.

mod identify_adaptive;
mod lecture_2r;
mod lqr;
