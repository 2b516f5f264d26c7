; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 02-attained.smt2
; proof: beyond-small-S (claims: beyond-small-S)
; step 02-attained: rewards 1 and 1 - eps_R attain it
; lemmas: bellman_unique, bellman
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V Real) ; V(s)
(declare-const W Real) ; V_hat(s)
(declare-const eps_R Real) ; reward error
(declare-const eps_T Real) ; L1 transition error
(declare-const gamma Real) ; discount
(declare-const r Real) ; R(s)
(declare-const rh Real) ; R_hat(s)
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1
(assert (and (= V (+ r (* gamma V))) (= W (+ rh (* gamma W))))) ; [lemma: bellman] one state: both models return all mass to it
(assert (and (= r 1.0) (= rh (- 1.0 eps_R)))) ; [definition: the witness]
(define-fun goal () Bool (= (- V W) (/ eps_R (- 1.0 gamma))))
(assert (not goal))
(check-sat)
