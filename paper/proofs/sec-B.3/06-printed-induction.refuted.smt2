; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 06-printed-induction.refuted.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 06-printed-induction: 'the same algebraic steps as in the main body': ||M^t||_1 >= b^t by Eq. 4.10's induction with b = gamma - (|S| - 1) eps_T in place of 1 - eps_T/2; b < 0 when (|S| - 1) eps_T > gamma, and then the step fails (an even power of b is positive while the overlap can be 0)
; lemmas: power_range
; expected answer: sat: the step is false as printed; (get-model) prints a counterexample
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const M Real) ; ||M^t_s||_1, the t-step overlap mass
(declare-const Mn Real) ; ||M^{t+1}_s||_1
(declare-const R_MAX Real) ; option rewards lie in [0, R_MAX]
(declare-const b Real) ; gamma - (|S| - 1) eps_T
(declare-const bn Real) ; b^(t+1)
(declare-const bt Real) ; b^t
(declare-const eps_R Real) ; option reward error
(declare-const eps_T Real) ; per-entry error of Eq. B.1
(declare-const gamma Real) ; discount (0 < gamma < 1)
(declare-const n Int) ; |S|, the number of abstract states
(declare-const o_min Real) ; min_s ||P_bar_s||_1
(assert (and (> gamma 0.0) (< gamma 1.0))) ; [domain] 0 < gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T gamma))) ; [domain] 0 <= eps_T <= gamma (entries lie in [0, gamma])
(assert (and (>= eps_R 0.0) (<= eps_R R_MAX) (> R_MAX 0.0))) ; [domain] 0 <= eps_R <= R_MAX
(assert (>= n 1)) ; [domain] |S| >= 1
(assert (let ((a!1 (- gamma (* (to_real (- n 1)) eps_T))))
  (= b a!1))) ; [definition: b]
(assert (>= Mn (* M o_min))) ; [proof: eq-4.10/07-chain-to-min] lines 1-7 of the chain before Eq. 4.10, which use only non-negative entries
(assert (>= o_min b)) ; [premise: step 05 at the minimising state]
(assert (and (>= M 0.0) (>= Mn 0.0) (>= o_min 0.0))) ; [domain] masses are non-negative
(assert (>= M bt)) ; [premise: induction hypothesis]
(assert (= bn (* b bt))) ; [lemma: power_range] b^(t+1) = b b^t
(define-fun goal () Bool (>= Mn bn))
(assert (not goal))
(check-sat)
(get-model)
