//! Symmetric composition coefficients (see the table in the module docs of
//! [`crate::splitting`]).

#![allow(clippy::excessive_precision, clippy::unreadable_literal)]

use super::SplittingError;

/// Suzuki (1990): γ = 1/(4 − 4^{1/3}) four times, 1 − 4γ in the middle.
const SUZUKI4: [f64; 5] = [
    0.4144907717943757371423540628607614957117,
    0.4144907717943757371423540628607614957117,
    -0.657963087177502948569416251443045982847,
    0.4144907717943757371423540628607614957117,
    0.4144907717943757371423540628607614957117,
];

/// Kahan & Li (1997), s9odr6a.
const KAHAN_LI6: [f64; 9] = [
    0.39216144400731413927925056,
    0.33259913678935943859974864,
    -0.70624617255763935980996482,
    0.08221359629355080023149045,
    0.79854399093482996339895035,
    0.08221359629355080023149045,
    -0.70624617255763935980996482,
    0.33259913678935943859974864,
    0.39216144400731413927925056,
];

/// Kahan & Li (1997), s17odr8a.
const KAHAN_LI8: [f64; 17] = [
    0.13020248308889008087881763,
    0.56116298177510838456196441,
    -0.38947496264484728640807860,
    0.15884190655515560089621075,
    -0.39590389413323757733623154,
    0.18453964097831570709183254,
    0.25837438768632204729397911,
    0.29501172360931029887096624,
    -0.60550853383003451169892108,
    0.29501172360931029887096624,
    0.25837438768632204729397911,
    0.18453964097831570709183254,
    -0.39590389413323757733623154,
    0.15884190655515560089621075,
    -0.38947496264484728640807860,
    0.56116298177510838456196441,
    0.13020248308889008087881763,
];

/// The order of a [`super::TopSplitting`]: the Strang splitting of (Bog2) and its symmetric
/// compositions (coefficients and literature in the module docs of [`crate::splitting`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SplittingOrder {
    /// Order 2: the Strang splitting of (Bog2) itself.
    Two,
    /// Order 4 on (Bog2): Suzuki's (1990) five-stage fractal composition.
    Four,
    /// Order 6 on (Bog2): Kahan & Li (1997) s9odr6a, nine stages.
    Six,
    /// Order 8 on (Bog2): Kahan & Li (1997) s17odr8a, seventeen stages.
    Eight,
}

impl SplittingOrder {
    /// All orders of the (Bog2) splitting, lowest first.
    pub const ALL: [SplittingOrder; 4] = [
        SplittingOrder::Two,
        SplittingOrder::Four,
        SplittingOrder::Six,
        SplittingOrder::Eight,
    ];

    /// The (Bog2) splitting order from its number (2, 4, 6 or 8); other numbers give
    /// [`SplittingError::UnknownOrder`].
    pub fn from_order(p: usize) -> Result<Self, SplittingError> {
        match p {
            2 => Ok(SplittingOrder::Two),
            4 => Ok(SplittingOrder::Four),
            6 => Ok(SplittingOrder::Six),
            8 => Ok(SplittingOrder::Eight),
            _ => Err(SplittingError::UnknownOrder {
                order: p,
                available: "2, 4, 6, 8",
            }),
        }
    }

    /// The order of accuracy p (global error `O(h^p)` on (Bog2)).
    pub fn order(self) -> usize {
        match self {
            SplittingOrder::Two => 2,
            SplittingOrder::Four => 4,
            SplittingOrder::Six => 6,
            SplittingOrder::Eight => 8,
        }
    }

    /// The palindromic composition coefficients γ_1, …, γ_s (they sum to 1) of the Strang
    /// step of (Bog2).
    pub fn coefficients(self) -> &'static [f64] {
        match self {
            SplittingOrder::Two => &[1.0],
            SplittingOrder::Four => &SUZUKI4,
            SplittingOrder::Six => &KAHAN_LI6,
            SplittingOrder::Eight => &KAHAN_LI8,
        }
    }

    /// A short name with the source of the coefficients (for tables of (Bog2) runs).
    pub fn name(self) -> &'static str {
        match self {
            SplittingOrder::Two => "Strang (order 2)",
            SplittingOrder::Four => "Suzuki 1990, 5 stages (order 4)",
            SplittingOrder::Six => "Kahan-Li 1997 s9odr6a (order 6)",
            SplittingOrder::Eight => "Kahan-Li 1997 s17odr8a (order 8)",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Σγ = 1 and Σγ^k = 0 for odd 3 ≤ k < p (necessary conditions), and palindromy.
    #[test]
    fn moment_conditions() {
        for o in SplittingOrder::ALL {
            let g = o.coefficients();
            let s: f64 = g.iter().sum();
            assert!((s - 1.0).abs() < 4e-16, "{o:?}: sum {s}");
            for k in (3..o.order()).step_by(2) {
                let m: f64 = g.iter().map(|x| x.powi(k as i32)).sum();
                assert!(m.abs() < 1e-15, "{o:?}: sum of γ^{k} = {m}");
            }
            for i in 0..g.len() {
                assert_eq!(g[i], g[g.len() - 1 - i]);
            }
        }
    }
}
