//! Compile a `.smc` file and print the report and the formatted code (a development aid).
fn main() {
    let path = std::env::args().nth(1).unwrap_or_default();
    let src = std::fs::read_to_string(&path).unwrap_or_default();
    match smc_dsl::compile_str(&src, smc_dsl::CodegenOptions::default()) {
        Ok(c) => {
            println!("{}", c.design.report.table());
            match smc_dsl::format_code(&c.code) {
                Ok(s) => println!("{s}"),
                Err(e) => println!("unformattable: {e}\n{}", c.code),
            }
        }
        Err(e) => {
            for e in e.into_iter() {
                let s = e.span().start();
                println!("error at {}:{}: {}", s.line, s.column, e);
            }
        }
    }
}
