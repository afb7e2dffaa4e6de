//! The chapter-7 section of the thesis report (filled in below).
