//! The thesis report: runs every example and prints one line per example.
fn main() {
    for r in smc_examples::ch6::run_all() {
        let m = &r.run.metrics;
        println!(
            "{:<16} {:<32} t_r={:<8} max|σ|after={:<10} steady max|σ|={:<10.4} steady max|e1|={:<10.4} TV(u)/s={:<10.2} steadyTV/s={:<10.3} faults={}",
            r.name,
            r.case,
            m.reaching_time.map_or("-".into(), |t| format!("{t:.3}")),
            m.max_abs_sigma_after_reach.map_or("-".into(), |t| format!("{t:.4}")),
            r.run.steady_max_abs_sigma,
            r.run.steady_max_abs_e1,
            m.chattering_index,
            r.run.steady_chattering,
            r.run.faults
        );
    }
}
