//! The chapter-3 section of the thesis report (filled in below).
